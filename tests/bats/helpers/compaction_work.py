"""The compaction work of a collide run against the work integral of Eq. 9.

For every particle of the run's output, the pressure's work along the path
of Eq. 9 from its initial filling factor phi_i to its final phi (the elastic
line of K(phi_i) up to Sigma, then p = Sigma(phi); docs/model.md Sects. 1-2),
  W_a = int p(phi) dV,  dV = -m / (rho_s phi^2) dphi,
less the bulk elastic energy it still stores at the end (its elastic line
through the final phi0), summed over the particles that compacted, is the
work that plastic compaction took. Prints that sum, the run's
/log/work_plastic_compaction at its end and their relative difference.
Usage: compaction_work.py INPUT.h5 OUTPUT.h5 [BODY ...]  (bodies to count)
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "python"))
import dustsph  # noqa: E402

# docs/model.md Sect. 1, the paper's constants (Eqs. 5-6)
RHO_S, K0, PHI_RBD, GAMMA = 2000.0, 4.5e3, 0.15, 4.0
P_M, DELTA, PHI_MIN, PHI_MAX, EPS = 260.0, 0.58, 0.12, 0.58, 0.005


def bulk_modulus(phi):
    return K0 * (phi / PHI_RBD) ** GAMMA


def sigma(phi):
    f = np.maximum(phi, PHI_MIN + EPS)
    return P_M * ((PHI_MAX - PHI_MIN) / (PHI_MAX - f) - 1.0) ** (DELTA * np.log(10.0))


def line_energy(m, phi, phi0):
    """-int p dV on the elastic line of phi0 from phi0 to phi [J]."""
    e = phi / phi0 - 1.0
    return m * bulk_modulus(phi0) / (phi0 * RHO_S) * (np.log1p(e) - e / (1.0 + e))


def path_work(m, phi_i, phi_end, n=4000):
    """int p dV along Eq. 9's loading path from phi_i to phi_end [J]."""
    phi = np.linspace(phi_i, phi_end, n)
    p = np.minimum(bulk_modulus(phi_i) * (phi / phi_i - 1.0), sigma(phi))
    return np.trapz(p * m / (RHO_S * phi ** 2), phi)


def main():
    pin, pout = dustsph.read_particles(sys.argv[1]), dustsph.read_particles(sys.argv[2])
    bodies = [int(b) for b in sys.argv[3:]]
    order_in = np.argsort(pin["id"])
    order_out = np.argsort(pout["id"])
    m = pout["mass"][order_out]
    phi_i = pin["density"][order_in] / RHO_S
    phi = pout["density"][order_out] / RHO_S
    phi0 = pout["reference_filling_factor"][order_out]
    body = pout["body"][order_out]
    keep = np.isin(body, bodies) if bodies else np.ones(len(m), bool)
    compacted = keep & (phi0 > phi_i * (1 + 1e-9))
    expected = sum(path_work(m[a], phi_i[a], phi[a]) - line_energy(m[a], phi[a], phi0[a])
                   for a in np.flatnonzero(compacted))
    booked = dustsph.read_log(sys.argv[2])["work_plastic_compaction"][-1]
    print(f"compacted {compacted.sum()} expected {expected:.6e} booked {booked:.6e} "
          f"relative {(booked - expected) / expected:.3e}")


if __name__ == "__main__":
    main()
