"""dustsph in Python: read the pipeline's files and make its reports.

    import sys; sys.path.insert(0, "python")    # or PYTHONPATH=python
    import dustsph
    p = dustsph.read_particles("runs/example/out.h5")
    p["position"], p.units["position"], p.attrs["time"]
    phi = dustsph.filling_factor(p)

Modules:
  files    readers: read_particles, read_fragments, read_fourpop, read_log,
           read_run, read_digest, read_group, read_attrs; the scene stored
           in a file (scene, scene_value, rho_s, filling_factor)
  digest   write_digest: the run digest of a sweep run
  paper    the paper's reference values and the sweeps' resolutions
  physics  energies in the centre-of-mass frame, rank correlation
  stages   fof + fourpop on a snapshot (populations)
  tables   number formats, Markdown tables, CSV files
  ensemble the threshold as a probability: the logistic fit of P(fragment | v)
  plot     matplotlib without a display
  edit     changing a particle file in place (test data, initial fields)
"""
from .files import (Data, collide_version, filling_factor, has, read_attrs, read_digest, read_fourpop,
                    read_fragments, read_group, read_log, read_parameters, read_particles, read_provenance,
                    read_run, rho_s, run_name_values, scene,
                    scene_value, value)
from .physics import bulk_energy, kinetic_energy_com, log_kinetic_com, spearman

__all__ = ["Data", "collide_version", "filling_factor", "has", "read_attrs", "read_digest", "read_fourpop",
           "read_fragments", "read_group", "read_log", "read_parameters", "read_particles", "read_provenance", "read_run", "rho_s", "run_name_values",
           "scene", "scene_value", "value", "bulk_energy", "kinetic_energy_com", "log_kinetic_com", "spearman"]
from . import digest, edit, ensemble, paper, physics, plot, stages, tables  # noqa: E402,F401
