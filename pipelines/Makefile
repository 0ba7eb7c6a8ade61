# dustsph pipelines: make-driven sweeps that chain the tools.
# Run from the top level (`make initial`, `make validate`, `make bench`) or
# here with `make -C pipelines TARGET`. The tools must be built (`make`).
# Each section below is one sweep: its variables, rules and report target.
# Intermediate files go to runs/ (not tracked); reports and figures to docs/.

ROOT := ..
BIN  := $(ROOT)/bin
RUNS := $(ROOT)/runs
DOCS := $(ROOT)/docs
PY   := /usr/bin/python3

# --- where the expensive commands run (docs/performance.md, "Sweeps on a cluster") --
# The sweeps' expensive commands are each run's collide (paper, outcome) and
# each bisected row of the threshold (threshold.py, which runs its collides).
# LAUNCH: a prefix for them, e.g. inside a Slurm allocation
#   make -j8 paper RES=full LAUNCH="srun --exclusive -N1 -n1 -c16" THREADS=16
# Empty (the default), the commands are today's, word for word.
# SUBMIT=sbatch: each of them is a batch job of its own, which make waits
# for (sbatch --wait), so the digest is made and committed as the run ends;
# make -jN keeps N jobs in the queue. SBATCH_ARGS are added to each sbatch
# (e.g. "-c16 -t 2:00:00"). A job's name is its run folder, and a job waits
# for an earlier one of the same name (--dependency=singleton), so a make
# restarted while jobs still run does not run a collide twice at once; the
# job skips a collide whose output is newer than its input. The job's
# stdout and stderr go to slurm-<jobid>.out in the run folder, the stages'
# own logs where they go without SUBMIT. A killed job leaves collide's
# checkpoint (written on SIGTERM): make again resumes it.
LAUNCH      ?=
SUBMIT      ?=
SBATCH_ARGS ?=
# shell_quote(text): text in single quotes for sh.
shell_quote = '$(subst ','\'',$(1))'
# as_job(folder, command[, target, prerequisite]): the command, or with
# SUBMIT set, a batch job that runs it in this folder (the working directory
# of make); with a target, the job does nothing if target is newer than
# prerequisite when it starts.
as_job = $(if $(SUBMIT),mkdir -p $(1) && $(SUBMIT) --wait --job-name=$(abspath $(1)) --dependency=singleton \
  --output=$(1)/slurm-%j.out $(SBATCH_ARGS) --wrap $(call shell_quote,$(if $(3),[ $(3) -nt $(4) ] || )$(2)),$(2))

.PHONY: all initial
all: initial

# ==============================================================================
# Initial conditions: the paper's Table 1, Fig. 1 and Fig. 2 (mkgrid, seedclumps)
# ==============================================================================
# The paper scene (pipelines/scenes/paper.toml), then seedclumps with seed 1
# for phi_sigma = 0 ... 0.05: one clump pattern, six contrasts (docs/model.md Sect. 5).

IC_DIR    := $(RUNS)/initial
IC_SIGMAS := 0.00 0.01 0.02 0.03 0.04 0.05
IC_SEED   := 1
IC_ROWS   := $(IC_SIGMAS:%=$(IC_DIR)/sigma_%.txt)
# The seed check: phi_sigma = 0.03 with other seeds (how much the FWHM varies).
IC_SEEDS  := 2 3 4 5
IC_SEED_ROWS := $(IC_SEEDS:%=$(IC_DIR)/sigma_0.03_seed%.txt)
IC_FIGS   := $(DOCS)/figures/fig1_phi_distribution.png $(DOCS)/figures/fig2_target_slice.png

initial: $(DOCS)/initial-conditions.md $(IC_FIGS)

$(IC_DIR)/grid.h5: scenes/paper.toml $(BIN)/mkgrid
	@mkdir -p $(@D)
	$(BIN)/mkgrid --force --config $< -o $@

# seedclumps prints a header and one row (sigma_algorithmic, sigma_std, ...).
$(IC_DIR)/sigma_%.txt: $(IC_DIR)/grid.h5 $(BIN)/seedclumps
	$(BIN)/seedclumps --force $< -o $(IC_DIR)/sigma_$*.h5 --set clumps.sigma=$* --set clumps.seed=$(IC_SEED) > $@.part
	mv $@.part $@

$(IC_DIR)/sigma_0.03_seed%.txt: $(IC_DIR)/grid.h5 $(BIN)/seedclumps
	$(BIN)/seedclumps --force $< -o $(IC_DIR)/sigma_0.03_seed$*.h5 --set clumps.sigma=0.03 --set clumps.seed=$* > $@.part
	mv $@.part $@

$(IC_FIGS) &: $(IC_ROWS) $(ROOT)/pipelines/initial/plot-initial.py
	$(PY) $(ROOT)/pipelines/initial/plot-initial.py --runs $(IC_DIR) --sigmas $(IC_SIGMAS) --out $(DOCS)/figures

$(DOCS)/initial-conditions.md: $(IC_ROWS) $(IC_SEED_ROWS) $(ROOT)/pipelines/initial/initial-report.py
	$(PY) $(ROOT)/pipelines/initial/initial-report.py --runs $(IC_DIR) --sigmas $(IC_SIGMAS) -o $@

# ==============================================================================
# Validation of collide: conservation, rest, elastic wave, rubber rings,
# compaction (docs/validation.md). Scenes and the analysis script are in
# validation/; each analysis writes its numbers as JSON and its figure, and
# validate.py report writes the report from the JSON. A failed acceptance
# does not stop the sweep (the report says FAIL); `make validate` then
# exits non-zero at the end. The viscous wave (wave_visc) is a measurement,
# not an acceptance: it is left out of that count.
# ==============================================================================

VAL_DIR  := $(RUNS)/validation
VAL      := validation
VPY      := $(PY) $(VAL)/validate.py
FIG      := $(DOCS)/figures
# The pulse speed at three resolutions (dx, h = 3.75 dx, pulse width 15 mm).
WAVE_DXS := 4e-3 3e-3 2e-3
VAL_JSON := $(VAL_DIR)/conservation.json $(VAL_DIR)/conservation_oblique.json $(VAL_DIR)/rest.json \
            $(WAVE_DXS:%=$(VAL_DIR)/wave_%.json) $(VAL_DIR)/wave_visc_3e-3.json $(VAL_DIR)/rings_as.json $(VAL_DIR)/rings_noas.json \
            $(VAL_DIR)/compaction.json
# Extra collide options for the scenes of the production pair loop (a, b, e
# and the viscous wave), e.g. the single-precision check of
# docs/performance.md:
#   make -C pipelines VAL_DIR=../runs/validation_single FIG=../runs/validation_single \
#     VAL_SET="--set sph.pair_precision=single" ../runs/validation_single/rest.json
VAL_SET  ?=
# Run the analysis, keep its JSON whatever the verdict.
ANALYSE   = $(VPY) $(1) --json $@.part || true; test -s $@.part && mv $@.part $@

.PHONY: validate
validate: $(DOCS)/validation.md
	@$(PY) -c 'import json,sys; r={f: json.load(open(f)) for f in sys.argv[1:]}; bad=[f for f in r if not r[f]["pass"]]; print("validate:", len(r)-len(bad), "passed,", len(bad), "failed", bad); sys.exit(1 if bad else 0)' $(filter-out %_visc_3e-3.json,$(VAL_JSON))

$(DOCS)/validation.md: $(VAL_JSON) $(VAL)/validate.py $(VAL)/report.md.in
	$(VPY) report --template $(VAL)/report.md.in --runs $(VAL_DIR) --version "$$($(BIN)/collide --version)" -o $@

# (a) the small collision at 12.5 m/s, head-on and off-centre (b = 0.03 m)
$(VAL_DIR)/conservation.json: $(VAL)/conservation.toml $(BIN)/mkgrid $(BIN)/collide
	@mkdir -p $(@D)
	$(BIN)/mkgrid --force --quiet --config $< -o $(VAL_DIR)/cons_in.h5
	$(BIN)/collide --force --quiet $(VAL_DIR)/cons_in.h5 -o $(VAL_DIR)/cons_out.h5 $(VAL_SET)
	$(call ANALYSE,conservation $(VAL_DIR)/cons_in.h5 $(VAL_DIR)/cons_out.h5 $(VAL_DIR)/cons_out.snap00?.h5 --plot $(FIG)/val_conservation.png)

$(VAL_DIR)/conservation_oblique.json: $(VAL)/conservation.toml $(BIN)/mkgrid $(BIN)/collide
	@mkdir -p $(@D)
	$(BIN)/mkgrid --force --quiet --config $< --set projectile.impact_parameter=0.03 -o $(VAL_DIR)/consb_in.h5
	$(BIN)/collide --force --quiet $(VAL_DIR)/consb_in.h5 -o $(VAL_DIR)/consb_out.h5 $(VAL_SET)
	$(call ANALYSE,conservation $(VAL_DIR)/consb_in.h5 $(VAL_DIR)/consb_out.h5 $(VAL_DIR)/consb_out.snap00?.h5 --plot $(FIG)/val_conservation_oblique.png)

# (b) a clumpy dust sphere at rest with 1 mm/s noise, 20 crossing times
$(VAL_DIR)/rest.json: $(VAL)/rest.toml $(BIN)/mkgrid $(BIN)/seedclumps $(BIN)/collide $(BIN)/fof
	@mkdir -p $(@D)
	$(BIN)/mkgrid --force --quiet --config $< -o $(VAL_DIR)/rest_grid.h5
	$(BIN)/seedclumps --force --quiet $(VAL_DIR)/rest_grid.h5 -o $(VAL_DIR)/rest_in.h5 --set clumps.sigma=0.05 > /dev/null
	$(BIN)/collide --force --quiet $(VAL_DIR)/rest_in.h5 -o $(VAL_DIR)/rest_out.h5 $(VAL_SET)
	$(BIN)/fof --force --quiet $(VAL_DIR)/rest_out.h5 -o $(VAL_DIR)/rest_fof.h5
	$(call ANALYSE,rest $(VAL_DIR)/rest_in.h5 $(VAL_DIR)/rest_out.h5 $(VAL_DIR)/rest_fof.h5 --plot $(FIG)/val_rest.png)

# (c) a one-way P pulse in an elastic block, at three resolutions
$(VAL_DIR)/wave_%.json: $(VAL)/wave.toml $(BIN)/mkgrid $(BIN)/collide
	@mkdir -p $(@D)
	$(BIN)/mkgrid --force --quiet --config $< --set lattice.spacing=$* \
	  --set sph.smoothing_length=$$($(PY) -c 'print(3.75*$*)') -o $(VAL_DIR)/wave_$*_grid.h5
	$(VPY) wave-init $(VAL_DIR)/wave_$*_grid.h5 -o $(VAL_DIR)/wave_$*_in.h5 --width 15e-3 --start 3
	$(BIN)/collide --force --quiet $(VAL_DIR)/wave_$*_in.h5 -o $(VAL_DIR)/wave_$*_out.h5
	$(call ANALYSE,wave $(VAL_DIR)/wave_$*_out.snap00?.h5 --plot $(FIG)/val_wave_$*.png)

# the same with the default artificial viscosity, at dx = 3 mm
$(VAL_DIR)/wave_visc_3e-3.json: $(VAL_DIR)/wave_3e-3.json
	$(BIN)/collide --force --quiet $(VAL_DIR)/wave_3e-3_in.h5 -o $(VAL_DIR)/wave_visc_3e-3_out.h5 --set sph.alpha=1 --set sph.beta=2 $(VAL_SET)
	$(call ANALYSE,wave $(VAL_DIR)/wave_visc_3e-3_out.snap00?.h5 --plot $(FIG)/val_wave_visc_3e-3.png)

# (d) rubber rings with and without artificial stress
$(VAL_DIR)/rings_as.json $(VAL_DIR)/rings_noas.json: $(VAL_DIR)/rings_%.json: $(VAL)/rings.toml $(BIN)/mkgrid $(BIN)/collide $(BIN)/fof
	@mkdir -p $(@D)
	$(BIN)/mkgrid --force --quiet --config $< $(if $(filter noas,$*),--set sph.artificial_stress=0) -o $(VAL_DIR)/rings_$*_in.h5
	$(BIN)/collide --force --quiet $(VAL_DIR)/rings_$*_in.h5 -o $(VAL_DIR)/rings_$*_out.h5
	$(BIN)/fof --force --quiet $(VAL_DIR)/rings_$*_out.h5 -o $(VAL_DIR)/rings_$*_fof.h5
	$(call ANALYSE,rings $(VAL_DIR)/rings_$*_in.h5 $(VAL_DIR)/rings_$*_out.h5 $(VAL_DIR)/rings_$*_fof.h5 $(VAL_DIR)/rings_$*_out.snap0??.h5 --plot $(FIG)/val_rings_$*.png)

# (e) uniaxial compaction of a dust block between pistons
$(VAL_DIR)/compaction.json: $(VAL)/compaction.toml $(BIN)/mkgrid $(BIN)/collide
	@mkdir -p $(@D)
	$(BIN)/mkgrid --force --quiet --config $< -o $(VAL_DIR)/comp_in.h5
	$(BIN)/collide --force --quiet $(VAL_DIR)/comp_in.h5 -o $(VAL_DIR)/comp_out.h5 $(VAL_SET)
	$(call ANALYSE,compaction $(VAL_DIR)/comp_in.h5 $(VAL_DIR)/comp_out.snap0??.h5 $(VAL_DIR)/comp_out.h5 --plot $(FIG)/val_compaction.png)

# ==============================================================================
# The paper-reproduction sweep (Tables 2 and 3, Figs. 1-9): pipelines/paper.mk
# ==============================================================================
include paper.mk
include outcome.mk
include threshold.mk
include ensemble.mk
include dissipation.mk
include energy.mk
include bench.mk

# ==============================================================================
# Numerical stability (docs/stability.md): pipelines/stability.mk
# ==============================================================================
include stability.mk

# ==============================================================================
# Error against run time (docs/accuracy.md): pipelines/accuracy.mk
# ==============================================================================
include accuracy.mk
