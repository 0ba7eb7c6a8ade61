"""The paper's reference values (Geretshauser, Speith & Kley 2011, A&A 536,
A104) and the sweeps' resolutions, in one place for every report."""
import csv
import os

# Tables 2 and 3 of the paper, one row a (phi_sigma, v0): pipelines/paper/paper_values.csv.
PAPER_VALUES = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "pipelines", "paper",
                                             "paper_values.csv"))

# The paper's bodies: 238,238 target and 51,477 projectile particles of 1.2303e-5 kg.
PARTICLE_MASS = 1.2303e-5  # kg
N_TARGET, N_PROJECTILE = 238238, 51477
M_TARGET, M_PROJECTILE = N_TARGET * PARTICLE_MASS, N_PROJECTILE * PARTICLE_MASS  # kg
N_PARTICLES_TEXT = "289,715"  # the particle count the paper states

# Table 1: the FWHM measure of the filling factor's spread for each phi_sigma.
FWHM = {0.01: 0.0085, 0.02: 0.018, 0.03: 0.027, 0.04: 0.034, 0.05: 0.042}

# Table 2 at phi_sigma = 0: m1/m_tot and N_pw at 10 and 12.5 m/s.
HOMOGENEOUS = {"10": (1.00, 17), "12.5": (0.54, 123)}

# The fragmentation threshold of the paper and of its companion paper.
THRESHOLD_TEXT = ("the paper: sticks at 10 (m1/m_tot 1.00), fragments at 12.5 m/s (0.54); "
                  "its companion: breaks between 11.5 and 12.5")

# The matrix density of SiO2 dust (docs/model.md Sect. 1), kg/m^3.
RHO_S = 2000.0

# The sweeps' resolutions: lattice spacing dx and smoothing length h [m],
# h = 3.75 dx but where the name says otherwise.
RESOLUTIONS = {
    "quarter": (10.4e-3, 39e-3),
    "half": (5.2e-3, 19.5e-3),
    "full": (2.6e-3, 9.75e-3),
    "fine": (2.0e-3, 7.5e-3),
    # at the quarter resolution's h with more neighbours (h = 5 dx): the
    # particle approximation refined at a fixed continuum
    "quarter-h5dx": (7.8e-3, 39e-3),
}
RESOLUTION_TEXT = {
    "fine": "fine (finer than the paper's: dx = 2.0 mm, h = 7.5 mm)",
    "full": "full (the paper's: dx = 2.6 mm, h = 9.75 mm)",
    "half": "half (dx = 5.2 mm, h = 19.5 mm)",
    "quarter": "quarter (dx = 10.4 mm, h = 39 mm)",
    "quarter-h5dx": "quarter's h at h = 5 dx (dx = 7.8 mm, h = 39 mm)",
    "scene": "the scene's own (see the command)",
}


def paper_values(path=PAPER_VALUES):
    """The paper's Tables 2 and 3: {(phi_sigma, v0): {column: value}} (floats,
    `note` as text), keys rounded to 6 decimals."""
    rows = {}
    with open(path) as fh:
        for row in csv.DictReader(line for line in fh if not line.startswith("#")):
            key = (round(float(row["phi_sigma"]), 6), round(float(row["v0"]), 6))
            rows[key] = {k: (float(v) if k != "note" else v) for k, v in row.items()}
    return rows
