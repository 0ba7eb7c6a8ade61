# ==============================================================================
# Validation (f) of collide: the paper's outcome for homogeneous bodies
# (stick at 10 m/s, fragment at 12.5 m/s) at several resolutions, and how
# m1/m_tot and N_pw depend on the end time of the run (snapshots every
# OUT_DT, each analysed with fof + fourpop). Report: docs/outcome.md.
#   make -C pipelines outcome OUT_RES="quarter half" OUT_T_END=0.3
# The committed report: quarter to 0.3 s, half to 0.14 s, plus
#   OUT_RES=half OUT_V=12.5 OUT_VARIANTS=avclassical OUT_T_END=0.14
# Variants of the choices of docs/model.md Sect. 8 run with, e.g.,
#   OUT_VARIANTS="default avclassical sqrtlimiter stageplastic support2h lagged"
# ==============================================================================

OUT_DIR      := $(RUNS)/outcome
OUT_RES      ?= quarter half
OUT_V        ?= 10 12.5
OUT_T_END    ?= 0.3
OUT_DT       ?= 0.02
OUT_VARIANTS ?= default
OUT_SNAPS     = $(shell $(PY) -c 'import sys; t,d=map(float,sys.argv[1:]); n=int(round(t/d)); print("[" + ",".join("%g" % (d*k) for k in range(1, n+1)) + "]")' $(OUT_T_END) $(OUT_DT))

# Resolution -> lattice spacing dx and smoothing length h = 3.75 dx; h2 is
# the doubled h of the support-2h variant.
res_dx_full    := 2.6e-3
res_h_full     := 9.75e-3
res_h2_full    := 19.5e-3
res_dx_half    := 5.2e-3
res_h_half     := 19.5e-3
res_h2_half    := 39e-3
res_dx_quarter := 10.4e-3
res_h_quarter  := 39e-3
res_h2_quarter := 78e-3
# Finer than the paper's (issue of the finer run; docs/outcome/threshold.md):
# dx 2.0 mm, h 7.5 mm, about 640,000 particles.
res_dx_fine    := 2.0e-3
res_h_fine     := 7.5e-3
res_h2_fine    := 15e-3
res_set_full    := --set lattice.spacing=$(res_dx_full) --set sph.smoothing_length=$(res_h_full)
res_set_half    := --set lattice.spacing=$(res_dx_half) --set sph.smoothing_length=$(res_h_half)
res_set_quarter := --set lattice.spacing=$(res_dx_quarter) --set sph.smoothing_length=$(res_h_quarter)
# Variants of the choices of docs/model.md (Sects. 3-4), measured in docs/outcome.md.
var_set_default      :=
var_set_noswitch     := --set sph.av_switch=none
var_set_lagged       := --set sph.av_switch=balsara_lagged
var_set_avclassical := --set sph.alpha=0.5 --set sph.beta=0.5
var_set_avweak      := --set sph.alpha=0.25 --set sph.beta=0.25
var_set_sqrtlimiter := --set material.yield_limiter=sqrt
var_set_stageplastic := --set integrator.plastic_update=stage
# The default with the pair loop in single precision (docs/performance.md).
var_set_single      := --set sph.pair_precision=single
# The default with the step factors 1e-6 larger (relative): a perturbation
# of the size of the single precision's rounding, to tell how much of a
# difference between two runs the trajectory's own sensitivity makes.
var_set_nudged      := --set integrator.courant=0.3000003 --set integrator.force_factor=0.3000003
# A cubic spline of support 2h with the paper's h is ours with h doubled
# (7.5 dx, about 1,800 neighbours); the fof linking length follows it. A
# variant's h replaces the resolution's (a key may be set only once); `=`,
# not `:=`, since the recipe sets $(res) and $(var) first.
var_h_support2h = $(res_h2_$(res))
grid_set = --set lattice.spacing=$(res_dx_$(res)) --set sph.smoothing_length=$(or $(var_h_$(var)),$(res_h_$(res)))

OUT_CSVS := $(foreach r,$(OUT_RES),$(foreach v,$(OUT_V),$(foreach x,$(OUT_VARIANTS),$(OUT_DIR)/$(r)_v$(v)_$(x)/outcome.csv)))

.PHONY: outcome
outcome: $(DOCS)/outcome.md

# One run: mkgrid, collide with snapshots (resumable; behind LAUNCH, or a
# batch job of its own with SUBMIT: pipelines/Makefile), then the analysis.
# The tools are order-only: a rebuilt collide does not redo a finished run
# (an hour at full resolution); its version is in the run's provenance, and
# a run is redone by removing its directory.
$(OUT_DIR)/%/outcome.csv: $(ROOT)/pipelines/outcome/outcome-vs-time.py | $(BIN)/mkgrid $(BIN)/collide $(BIN)/fof $(BIN)/fourpop
	@mkdir -p $(@D)
	$(eval parts := $(subst _, ,$*))
	$(eval res := $(word 1,$(parts)))
	$(eval vel := $(patsubst v%,%,$(word 2,$(parts))))
	$(eval var := $(word 3,$(parts)))
	test -f $(@D)/grid.h5 || $(BIN)/mkgrid --quiet --config scenes/paper.toml $(grid_set) \
	  --set projectile.velocity=$(vel) $(var_set_$(var)) -o $(@D)/grid.h5
	$(call as_job,$(@D),$(LAUNCH) $(BIN)/collide --quiet --resume --force $(@D)/grid.h5 -o $(@D)/final.h5 \
	  --set run.t_end=$(OUT_T_END) --set 'run.snapshots=$(OUT_SNAPS)' 2> $(@D)/collide.log,$(@D)/final.h5,$(@D)/grid.h5)
	$(PY) $(ROOT)/pipelines/outcome/outcome-vs-time.py --bin $(BIN) --label $* --csv $@ $(@D)/final.snap[0-9][0-9][0-9].h5 $(@D)/final.h5 > $(@D)/outcome.txt

$(DOCS)/outcome.md: $(OUT_CSVS) $(ROOT)/pipelines/outcome/outcome-report.py outcome_notes.md outcome_preface.md
	$(PY) $(ROOT)/pipelines/outcome/outcome-report.py --out $@ --figure $(DOCS)/figures/outcome_vs_time.png --notes outcome_notes.md \
	  --threshold $(DOCS)/outcome/threshold.csv --preface outcome_preface.md $(OUT_CSVS)
