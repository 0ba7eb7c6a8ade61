#!/usr/bin/python3
"""The digest of one run of the paper sweep: what its tables and figures need.

A run folder of pipelines/paper.mk holds particle files of tens of MB
(collide input, collide output, fof output); they stay in runs/, out of git.
Its digest, a few tens of kB, is committed instead, so that the tables and
figures of a sweep are rebuilt from a fresh checkout
(pipelines/paper/paper-tables.py, pipelines/paper/paper-figures.py).

The digest is the run's fourpop.h5 (its attributes, /populations,
/power_law, /parameters and /provenance, unchanged) with, added:

  /fragments   the fof catalogue (mass, n_particles, mean_filling_factor,
               centre_of_mass, velocity, energies) of the final state
  /run         collide's /run attributes, the final time and step
  /census      collide's fragment census against time (empty if the run
               took none)
  /energy      from collide's step log: time and the kinetic energy in the
               centre-of-mass frame, E_kin - |P|^2 / (2 M) (J): the
               approach of the bodies, then the motion inside the merged
               body and of the fragments against each other (since
               format_version 2), and collide's energy ledger where its log
               has one (elastic_energy, work_*, energy_residual,
               energy_error: docs/collide.md; since format_version 3)
  /initial     the collide input: phi histogram (counts on phi_edges), and
               the central lattice plane of the target (the paper's Fig. 2):
               along (impact axis), across, phi per particle, dx
  /final       the final state: phi histogram of the particle mass (kg on
               phi_edges), and the view along the impact direction (the
               paper's Fig. 3): per pixel the fof fragment of the nearest
               particle to the viewer (-1: empty), its extent (m) and the
               fragments' particle counts

The digest is written by dustsph.digest.write_digest (python/dustsph) and read
by dustsph.read_digest.

usage: run-digest.py RUN_DIR OUT.h5
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dustsph.digest import write_digest  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("out")
    a = ap.parse_args()
    write_digest(a.run_dir, a.out)
    print("run-digest: %s -> %s (%.0f kB)" % (a.run_dir, a.out, os.path.getsize(a.out) / 1e3))


if __name__ == "__main__":
    sys.exit(main())
