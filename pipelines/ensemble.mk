# ==============================================================================
# The threshold as a probability (docs/outcome/threshold.md, "The threshold
# as a probability"): for one resolution, phi_sigma, clump radius and
# formulation, pipelines/ensemble/ensemble.py runs ENS_N realisations at each
# speed of the row (clump patterns clumps.seed = 1..ENS_N for clumpy bodies,
# random velocities of 1e-6 v0 seeded the same way for homogeneous ones) to
# the resolution's end time, and fits P(fragment | v) by maximum likelihood
# (python/dustsph/ensemble.py): v50 with its 68 % interval and the width of
# the transition. Runs are kept in runs/ensemble/<row>/v<speed>_r<r>/ and
# never run twice; an interrupted ensemble resumes (collide --resume).
#   make -C pipelines ensemble                       (the committed rows)
#   make -C pipelines ../runs/ensemble/half_s0_default/ensemble.csv
#   make -C pipelines ENS_JOBS=2 ENS_THREADS=1 ...   (two runs at a time)
# A row's folder is <res>_s<phi_sigma>_<formulation>[_rch]: the formulation
# is a variant of threshold.mk (th_set_<formulation>); _rch gives the clumps
# the radius R_c = h of the resolution (19.5 mm at half resolution, where
# the paper's 9.75 mm is 1.9 dx and no clump is resolved; the paper ties R_c
# to h). A row runs behind LAUNCH, or as a batch job with SUBMIT.
# Each row's runs are committed as docs/outcome/ensemble/<row>_runs.csv; the
# fits, the figure and the threshold page's section come from those alone.
# ==============================================================================

ENS_DIR := $(RUNS)/ensemble
ENS_N ?= 3
ENS_JOBS ?= 1
ENS_THREADS ?= 0
# The end times: no shorter than the slowest break-up seen at the resolution
# (the runs' t_breakup column says when each came apart).
ens_t_end_quarter := 0.5
ens_t_end_quarter-h5dx := 0.5
ens_t_end_half    := 0.3
ens_t_end_full    := 0.3
# The controls of the clump effect (docs/outcome/dissipation.md): the
# viscosity everywhere with the energy-consistent weights, and the default's
# weights with the momentum equation that conserves energy with them
# (sph.momentum = symmetric).
th_set_nsconsistent := $(TH_NOSWITCH) $(th_set_consistent)
th_set_symmetric    := --set sph.momentum=symmetric
th_set_nssymmetric  := $(TH_NOSWITCH) $(th_set_symmetric)
# The pair loop in single precision (sph.pair_precision = single), judged by
# its outcome distribution against the default's (docs/performance.md).
th_set_single       := --set sph.pair_precision=single
# The rows and their speeds [m/s], placed by the bisections' brackets
# (threshold_candidates.csv) and widened where the clumps are new.
# The clump effect at half resolution with resolved clumps (R_c = h), the
# default against the viscosity everywhere, and the two controls.
ENS_ROWS ?= half_s0_default half_s0.05_default_rch half_s0_noswitch half_s0.05_noswitch_rch \
            half_s0_symmetric half_s0_nsconsistent half_s0.05_symmetric_rch half_s0.05_nsconsistent_rch \
            half_s0_single $(ENS_CONVERGENCE)
ens_v_half_s0_default         := 12 13 14 15
ens_v_half_s0.05_default_rch  := 13 15 17 19
ens_v_half_s0_noswitch        := 20 21 22 23
ens_v_half_s0.05_noswitch_rch := 15 17 19 21
ens_v_half_s0_symmetric       := 11 13 15 17
ens_v_half_s0_nsconsistent    := 18 20 21 22 24
ens_v_half_s0.05_symmetric_rch    := 13 15 17 19
ens_v_half_s0.05_nsconsistent_rch := 15 17 19 20 21
ens_v_half_s0_single          := 12 13 14 15
# The threshold against resolution (docs/outcome/threshold.md): h
# proportional to dx (quarter against half), and at the quarter's h with
# more neighbours (quarter-h5dx: dx 7.8 mm, h = 5 dx), homogeneous.
ENS_CONVERGENCE := quarter_s0_default quarter_s0_noswitch quarter-h5dx_s0_default quarter-h5dx_s0_noswitch
ens_v_quarter_s0_default       := 14 15 16 17
ens_v_quarter_s0_noswitch      := 19 20 21 22
ens_v_quarter-h5dx_s0_default  := 13 14 15 16 17 19
ens_v_quarter-h5dx_s0_noswitch := 17 19 20 21 23

# ens_row_words(name): res, sig, var and rch of a row's folder name.
ens_row_words = $(eval parts := $(subst _, ,$(1)))$(eval res := $(word 1,$(parts)))$(eval \
  sig := $(patsubst s%,%,$(word 2,$(parts))))$(eval var := $(word 3,$(parts)))$(eval rch := $(word 4,$(parts)))
$(ENS_DIR)/%/ensemble.csv: $(BIN)/mkgrid $(BIN)/seedclumps $(BIN)/collide $(BIN)/fof $(BIN)/fourpop \
    $(ROOT)/pipelines/ensemble/ensemble.py $(ROOT)/python/dustsph/ensemble.py
	$(call ens_row_words,$*)
	$(if $(ens_v_$*),,$(error no speeds for the ensemble row $*: set ens_v_$* in pipelines/ensemble.mk))
	$(call as_job,$(@D),$(LAUNCH) $(PY) $(ROOT)/pipelines/ensemble/ensemble.py --bin $(BIN) --scene scenes/paper.toml \
	  --res $(res) --sigma $(sig) $(if $(rch),--clump-radius h) --speeds $(ens_v_$*) --realisations $(ENS_N) \
	  --t-end $(ens_t_end_$(res)) --jobs $(ENS_JOBS) --threads $(ENS_THREADS) --work $(@D) --label $(var) $(th_set_$(var)))

$(DOCS)/outcome/ensemble/%_runs.csv: $(ENS_DIR)/%/ensemble.csv
	@mkdir -p $(@D)
	cp $(ENS_DIR)/$*/runs.csv $@.part && mv $@.part $@

# The fits and the figure from the committed runs alone (no run folder).
ENS_COMMITTED = $(sort $(wildcard $(DOCS)/outcome/ensemble/*_runs.csv) $(ENS_ROWS:%=$(DOCS)/outcome/ensemble/%_runs.csv))
ens_report = $(PY) $(ROOT)/pipelines/ensemble/ensemble-report.py --out $(DOCS)/outcome/ensemble.csv \
  --figure $(DOCS)/figures/threshold_probability.png $(1)
.PHONY: ensemble ensemble-report
ensemble: $(ENS_ROWS:%=$(DOCS)/outcome/ensemble/%_runs.csv)
	$(call ens_report,$(ENS_COMMITTED))
	$(th_report)
ensemble-report:
	$(call ens_report,$(wildcard $(DOCS)/outcome/ensemble/*_runs.csv))

# Is the threshold converged? (docs/outcome/convergence.md): the homogeneous
# ensembles' v50 against h (h proportional to dx) and against dx at fixed h,
# with the bisection's brackets where a resolution has no ensemble.
.PHONY: convergence-report
convergence-report:
	$(PY) $(ROOT)/pipelines/ensemble/convergence-report.py --fits $(DOCS)/outcome/ensemble.csv \
	  --candidates $(DOCS)/outcome/threshold_candidates.csv --out $(DOCS)/outcome/convergence.md \
	  --figure $(DOCS)/figures/convergence.png --notes convergence_notes.md
