"""Running the pipeline's later stages from a report: fof and fourpop on a
collide snapshot."""
import os
import subprocess

from . import files

PHI_COMPACT = 0.42  # the paper's Fig. 6: > 85 % of the fragment mass ends above it


def populations(bin_dir, snap, work):
    """fof + fourpop on one snapshot (their files in `work`); returns
    fourpop's numbers (m1, N_pw, E_tot, outcome, ...) with the snapshot's
    time, total mass m_tot, compaction f_compact (the mass fraction at
    phi >= 0.42), largest phi_max and f_above_phi_max, the mass fraction at
    or above the scene's material.phi_max, where the compressive strength is
    infinite (docs/model.md Sect. 1)."""
    stem = os.path.join(work, os.path.basename(snap)[:-3])
    frag, pop = stem + ".fof.h5", stem + ".pop.h5"
    subprocess.run([os.path.join(bin_dir, "fof"), "--force", "--quiet", snap, "-o", frag], check=True)
    subprocess.run([os.path.join(bin_dir, "fourpop"), "--force", "--quiet", frag, "-o", pop], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    a = dict(files.read_fourpop(pop).attrs)
    p = files.read_particles(snap, ("mass", "density"))
    m = p["mass"]
    phi = files.filling_factor(p)
    a["time"] = float(p.attrs["time"])
    a["m_tot"] = float(m.sum())
    a["f_compact"] = float(m[phi >= PHI_COMPACT].sum() / m.sum())
    a["phi_max"] = float(phi.max())
    phi_max = float(files.scene_value(p.parameters, "material.phi_max", 0.58))
    a["f_above_phi_max"] = float(m[phi >= phi_max].sum() / m.sum())
    return a
