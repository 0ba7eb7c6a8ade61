# ==============================================================================
# The fragmentation threshold of the model (docs/outcome/threshold.csv): for
# each resolution, phi_sigma and variant, pipelines/threshold/threshold.py bisects the
# impact speed for the highest speed that sticks (m1/m_tot >= 0.95) and the
# lowest that fragments (m1/m_tot <= 0.8). Runs are kept in runs/threshold/
# and reused, so an interrupted sweep resumes. A row's bisection runs behind
# LAUNCH, or as a batch job of its own with SUBMIT (pipelines/Makefile).
#   make -C pipelines threshold                      (the committed rows)
#   make -C pipelines ../runs/threshold/quarter_s0_default/threshold.csv
#   make -C pipelines threshold-report    (the page from the committed tables)
# A directory is <res>_s<phi_sigma>_<variant>; each resolution has its end
# time and speed bracket below (the break-up of a merged body shows in the
# fragment census only once the pieces are more than h apart, which takes
# longer at coarse resolution: docs/outcome.md).
# ==============================================================================

TH_DIR  := $(RUNS)/threshold
th_t_end_quarter := 0.5
th_t_end_half    := 0.2
th_t_end_full    := 0.3
th_lo_quarter := 10
th_hi_quarter := 40
th_lo_half    := 6
th_hi_half    := 22
th_lo_full    := 10
th_hi_full    := 24
th_t_end_fine := 0.3
th_lo_fine    := 10
th_hi_fine    := 11
# Variants: the scene overrides of each candidate of docs/outcome.md. The
# default is the leapfrog with Balsara's switch. The candidates were screened
# on former defaults and keep them: Heun's scheme with the viscosity
# everywhere (TH_HEUN), then the leapfrog with the viscosity everywhere
# (TH_NOSWITCH, the lf... rows), so that each differs from its reference row
# (heun, noswitch) by its own change only.
TH_NOSWITCH := --set sph.av_switch=none
TH_HEUN_SCHEME := --set integrator.scheme=heun
TH_HEUN := $(TH_HEUN_SCHEME) $(TH_NOSWITCH)
th_set_default      :=
th_set_noswitch     := $(TH_NOSWITCH)
th_set_heun         := $(TH_HEUN)
th_set_avclassical  := $(TH_HEUN) --set sph.alpha=0.5 --set sph.beta=0.5
th_set_av0.1        := $(TH_HEUN) --set sph.alpha=0.1 --set sph.beta=0.1
th_set_sqrtlimiter  := $(TH_HEUN) --set material.yield_limiter=sqrt
th_set_stageplastic := $(TH_HEUN) --set integrator.plastic_update=stage
th_set_gradcorr     := $(TH_HEUN) --set sph.gradient_correction=velocity
th_set_masscont     := $(TH_HEUN) --set sph.continuity=mass
th_set_h2.5dx       := $(TH_HEUN) --h-over-dx 2.5
th_set_h5dx         := $(TH_HEUN) --h-over-dx 5
th_set_balsara      := $(TH_HEUN_SCHEME) --set sph.av_switch=balsara
th_set_av0.25       := $(TH_HEUN) --set sph.alpha=0.25 --set sph.beta=0.25
th_set_avcl+balsara := $(TH_HEUN_SCHEME) --set sph.alpha=0.5 --set sph.beta=0.5 --set sph.av_switch=balsara
th_set_tangent      := $(TH_HEUN) --set sph.av_sound_speed=tangent
# The step factors (integrator.courant = integrator.force_factor), with the
# leapfrog and with Heun's scheme.
th_set_c0.15        := $(TH_NOSWITCH) --set integrator.courant=0.15 --set integrator.force_factor=0.15
th_set_c0.45        := $(TH_NOSWITCH) --set integrator.courant=0.45 --set integrator.force_factor=0.45
th_set_heunc0.15    := $(TH_HEUN) --set integrator.courant=0.15 --set integrator.force_factor=0.15
th_set_heunc0.45    := $(TH_HEUN) --set integrator.courant=0.45 --set integrator.force_factor=0.45
# Some candidates again on the leapfrog (lf...); lfbalsara was the default's
# screening before it became the default (collide 93b026c, its switch pass
# summed in another order).
th_set_lfavclassical := $(TH_NOSWITCH) --set sph.alpha=0.5 --set sph.beta=0.5
th_set_lfav0.25      := $(TH_NOSWITCH) --set sph.alpha=0.25 --set sph.beta=0.25
th_set_lfbalsara     := --set sph.av_switch=balsara
th_set_lfsqrtlimiter := $(TH_NOSWITCH) --set material.yield_limiter=sqrt
th_set_lfmasscont    := $(TH_NOSWITCH) --set sph.continuity=mass
# The energy-consistent formulation on the default (docs/collide.md, the
# energy ledger): the strain rate and the continuity both with the momentum
# equation's weights m_b/rho_a, so that the semi-discrete system conserves
# energy; and the two conventions of miluphcuda's Sirono code that keep a
# plastic history, each alone on the default and on noswitch.
th_set_consistent    := --set sph.strain_rate_weight=own --set sph.continuity=mass
th_set_ownweight     := --set sph.strain_rate_weight=own
th_set_gated         := --set material.reset_memory=gated
th_set_yieldmodulus  := --set material.shear_modulus_from=yield
th_set_nsownweight   := $(TH_NOSWITCH) $(th_set_ownweight)
th_set_nsgated       := $(TH_NOSWITCH) $(th_set_gated)
th_set_nsyieldmodulus := $(TH_NOSWITCH) $(th_set_yieldmodulus)
th_set_gradall       := --set sph.gradient_correction=all
th_set_nsgradall     := $(TH_NOSWITCH) $(th_set_gradall)
# The group scene (pipelines/scenes/paper-miluphcuda.toml) as overrides of
# paper.toml: the four conventions and the viscosity everywhere, alpha 1, beta 2.
th_set_group := $(TH_NOSWITCH) --set sph.alpha=1 --set sph.beta=2 $(th_set_gated) $(th_set_yieldmodulus) \
                $(th_set_gradall) $(th_set_ownweight)
# A time-dependent viscosity coefficient instead of Balsara's switch (Morris
# & Monaghan 1997, docs/collide.md): alpha_a rises to alpha = 1 in converging
# flow and decays to 0.1 over h/(0.2 c) elsewhere.
th_set_mm := --set sph.av_switch=morris_monaghan
# and with the energy-consistent pair of weights (consistent, above).
th_set_mmconsistent := $(th_set_mm) $(th_set_consistent)
# and times Balsara's factor (lagged), the limiter of Cullen & Dehnen's form.
th_set_mmbalsara := --set sph.av_switch=morris_monaghan_balsara
th_set_mmbconsistent := $(th_set_mmbalsara) $(th_set_consistent)
# On the default (the leapfrog with Balsara's switch): the classical
# viscosity strength as well (alpha = beta = 0.5, see docs/collide.md).
th_set_avcl     := --set sph.alpha=0.5 --set sph.beta=0.5
# The initial filling factor (Meru et al. 2013 find homogeneous aggregates
# above phi ~ 0.37 weakened): the default at phi_i = 0.30, 0.40 and 0.45.
th_set_phi0.30  := --set material.phi_i=0.30
th_set_phi0.40  := --set material.phi_i=0.40
th_set_phi0.45  := --set material.phi_i=0.45
# The lattice's symmetry: a head-on impact along a lattice axis keeps the
# fourfold symmetry of the lattice, and the full-resolution 12.5 m/s body
# breaks into pieces that follow it. Two ways to break it, on the default:
# random velocities of 0.01 m/s rms (0.1 % of v0; the same seed for every
# speed) and an impact parameter of 5 mm (b / (R_t + R_p) = 0.03).
th_set_noise    := --set lattice.velocity_noise=0.01
th_set_b5mm     := --set projectile.impact_parameter=5e-3
# Balsara's switch from the previous step's velocity gradient (no pass of
# its own, docs/performance.md), against the default's rows.
th_set_lagged   := --set sph.av_switch=balsara_lagged
# At half resolution bracketed between 10 and 16 m/s (the default: 12/13).
th_args_half_s0_noise := --lo 10 --hi 16
th_args_half_s0_lagged := --lo 10 --hi 16
# A half-resolution row bracketed between 10 and 20 m/s on a 5 m/s grid (12.5 m/s run besides).
th_args_half_s0_av0.1  := --lo 10 --hi 20 --tol 5
# Balsara's switch on the leapfrog fragments at 14 m/s at half resolution:
# bracketed between 10 and 14 m/s on a 2 m/s grid.
th_args_half_s0_lfbalsara := --lo 10 --hi 14 --tol 2
# The classical viscosity strength on the default, at half resolution on a
# 2 m/s grid between 8 and 14 m/s.
th_args_half_s0_avcl := --lo 8 --hi 14 --tol 2
# The rows without the switch were bisected between 14 and 26 m/s at half resolution.
$(foreach r,half_s0_noswitch half_s0.02_noswitch half_s0.05_noswitch half_s0_heun half_s0_lfavclassical,\
  $(eval th_args_$(r) := --lo 14 --hi 26))
# The switches of the group scene alone and the group scene at half
# resolution, bracketed like the rows they differ from: each switch on the
# default between 10 and 18 m/s (the default: 12/13 to 15/17), on noswitch and
# the group scene between 14 and 26 m/s (noswitch: 16/17 to 21/22).
$(foreach s,0 0.02 0.05,$(foreach v,ownweight gated yieldmodulus gradall consistent,\
  $(eval th_args_half_s$(s)_$(v) := --lo 10 --hi 18)))
# The gradient correction's homogeneous row came out at 10/13 m/s, so its
# clumpy rows are bracketed lower, between 8 and 16 m/s.
$(foreach s,0.02 0.05,$(eval th_args_half_s$(s)_gradall := --lo 8 --hi 16))
$(foreach s,0 0.02 0.05,$(foreach v,nsownweight nsgated nsyieldmodulus nsgradall group,\
  $(eval th_args_half_s$(s)_$(v) := --lo 14 --hi 26)))
# The time-dependent viscosity at half resolution between 8 and 20 m/s (at
# quarter resolution 17/20 homogeneous and 13/15 at phi_sigma 0.05).
$(foreach s,0 0.02 0.05,$(foreach v,mm mmbalsara,$(eval th_args_half_s$(s)_$(v) := --lo 8 --hi 20)))
# The gradient correction on a 5 m/s grid between 20 and 25 m/s.
th_args_quarter_s0_gradcorr := --lo 20 --hi 25 --tol 5

# The rows of the default model (the issue's contract: four columns), and
# every row with its variant label and each run beside it.
TH_DEFAULT    ?= quarter_s0_default half_s0_default half_s0.02_default half_s0.05_default full_s0_default
TH_CANDIDATES ?= $(foreach v,default noswitch heun avclassical balsara av0.25 av0.1 avcl+balsara tangent h2.5dx sqrtlimiter masscont gradcorr \
                   c0.15 c0.45 heunc0.15 heunc0.45 lfavclassical lfav0.25 lfbalsara lfsqrtlimiter lfmasscont,quarter_s0_$(v)) \
                 quarter_s0_noise quarter_s0_b5mm half_s0_noise quarter_s0_avcl quarter_s0_phi0.30 quarter_s0_phi0.40 quarter_s0_phi0.45 half_s0_avcl \
                 half_s0_noswitch half_s0.02_noswitch half_s0.05_noswitch half_s0_heun half_s0_av0.1 half_s0_lfbalsara half_s0_lfavclassical \
                 quarter_s0_lagged half_s0_lagged full_s0_lagged \
                 quarter_s0_consistent quarter_s0.05_consistent quarter_s0_group quarter_s0.05_group \
                 half_s0_gated half_s0.05_gated \
                 quarter_s0_mm quarter_s0.05_mm quarter_s0_mmconsistent quarter_s0.05_mmconsistent half_s0_mm half_s0.05_mm \
                 quarter_s0_mmbalsara quarter_s0.05_mmbalsara quarter_s0_mmbconsistent quarter_s0.05_mmbconsistent \
                 half_s0_ownweight half_s0.05_ownweight half_s0_mmbalsara half_s0_yieldmodulus half_s0.05_mmbalsara \
                 half_s0.05_yieldmodulus half_s0_group half_s0.02_ownweight half_s0_gradall half_s0.05_gradall \
                 fine_s0_default half_s0_nsgated half_s0_nsyieldmodulus half_s0.05_nsgated half_s0.05_nsyieldmodulus \
                 half_s0.02_nsgated half_s0_nsownweight half_s0.02_gated half_s0.02_yieldmodulus half_s0.02_gradall half_s0.02_group half_s0.05_group half_s0.02_nsyieldmodulus half_s0.02_nsownweight half_s0.05_nsownweight half_s0.05_nsgradall half_s0_nsgradall half_s0.02_nsgradall

.PHONY: threshold
TH_FULL_V ?= 10 12.5
# The full-resolution rows' variants are outcome.mk's: default (collide's
# default; the committed rows ran the switch's own pass, the default then:
# their collide_version in threshold_runs.csv) and lagged (the switch lagged
# by one step). Since d2aab28 the default is the lagged switch: a rerun from
# nothing makes the default and lagged rows (here and at quarter and half
# resolution) from the same physics twice, and the pass's only as the
# variant lfbalsara (quarter, half). The committed default rows stay the
# pass's until they are rerun.
TH_FULL_VARIANTS := default lagged
# The lagged row (today's default's physics) has a run at 11 m/s as well.
th_full_v_lagged := 10 11 12.5
th_full_v = $(or $(th_full_v_$(1)),$(TH_FULL_V))
threshold: $(DOCS)/outcome/threshold.csv $(DOCS)/outcome/threshold_candidates.csv $(DOCS)/outcome/threshold_runs.csv \
           $(DOCS)/outcome/threshold.md $(foreach s,$(TH_FULL_VARIANTS),$(foreach v,$(call th_full_v,$(s)),$(DOCS)/outcome/full_v$(v)_$(s)_census.csv \
           $(DOCS)/outcome/full_v$(v)_$(s)_fragments.csv))

# th_row_words(name): res, sig and var of a row's folder name
# <res>_s<phi_sigma>_<variant>, set for the recipe that calls it.
th_row_words = $(eval parts := $(subst _, ,$(1)))$(eval res := $(word 1,$(parts)))$(eval \
  sig := $(patsubst s%,%,$(word 2,$(parts))))$(eval var := $(word 3,$(parts)))
$(TH_DIR)/%/threshold.csv: $(BIN)/mkgrid $(BIN)/seedclumps $(BIN)/collide $(BIN)/fof $(BIN)/fourpop $(ROOT)/pipelines/threshold/threshold.py
	$(call th_row_words,$*)
	$(call as_job,$(@D),$(LAUNCH) $(PY) $(ROOT)/pipelines/threshold/threshold.py --bin $(BIN) --scene scenes/paper.toml --res $(res) --sigma $(sig) \
	  --t-end $(th_t_end_$(res)) --lo $(th_lo_$(res)) --hi $(th_hi_$(res)) --work $(@D) --label $(var) $(th_set_$(var)) $(th_args_$*))

# The bodies' masses of a row (threshold.py --bodies-only: its start file,
# no collision), from which the report takes the kinetic energy of the
# centre-of-mass motion at each speed; committed for every row in
# docs/outcome/threshold_bodies.csv, so that the report needs no run folder.
$(TH_DIR)/%/bodies.csv: $(BIN)/mkgrid $(BIN)/seedclumps $(ROOT)/pipelines/threshold/threshold.py
	$(call th_row_words,$*)
	$(PY) $(ROOT)/pipelines/threshold/threshold.py --bodies-only --bin $(BIN) --scene scenes/paper.toml --res $(res) --sigma $(sig) \
	  --lo $(th_lo_$(res)) --work $(@D) --label $(var) $(th_set_$(var))

# At full resolution (half an hour a run) the row is bracketed by the
# outcome runs at the paper's two speeds (outcome.mk, snapshots every 0.05 s
# to 0.3 s) instead of bisected; finer than the paper's (res fine: dx 2.0 mm,
# h 7.5 mm, 636,386 particles; outcome.mk) the same, with the frozen default
# at FINE_V. A fine run took 7,976 s at 10 m/s (one thread beside other
# runs, the last 16 minutes two) and 3,761 s at 11 m/s (two idle threads;
# docs/outcome/threshold.md); it is resumable (collide writes
# its checkpoint every ten minutes of wall time and on SIGTERM).
FINE_V ?= 10 11
# TH_BRACKET_ROW(res, variant, speeds): the row from the outcome runs.
define TH_BRACKET_ROW
$(TH_DIR)/$(1)_s0_$(2)/threshold.csv: $(ROOT)/pipelines/threshold/threshold-row.py $(ROOT)/pipelines/threshold/threshold.py \
    $(foreach v,$(3),$(OUT_DIR)/$(1)_v$(v)_$(2)/outcome.csv)
	$(PY) $(ROOT)/pipelines/threshold/threshold-row.py --res $(1) --sigma 0 --label $(2) --work $$(@D) \
	  $(foreach v,$(3),$(v)=$(OUT_DIR)/$(1)_v$(v)_$(2))
endef
$(foreach s,$(TH_FULL_VARIANTS),$(eval $(call TH_BRACKET_ROW,full,$(s),$(call th_full_v,$(s)))))
$(eval $(call TH_BRACKET_ROW,fine,default,$(FINE_V)))
# TH_COMMITTED_RUNS(res): what is committed of each such run, its census at
# every snapshot and the catalogue of its largest fragments at the end; and
# its end time and snapshots.
define TH_COMMITTED_RUNS
$(DOCS)/outcome/$(1)_%_census.csv: $(OUT_DIR)/$(1)_%/outcome.csv
	cp $$< $$@.part && mv $$@.part $$@
$(DOCS)/outcome/$(1)_%_fragments.csv: $(OUT_DIR)/$(1)_%/outcome.csv $(ROOT)/pipelines/threshold/fragments-csv.py
	$(PY) $(ROOT)/pipelines/threshold/fragments-csv.py $(OUT_DIR)/$(1)_$$*/final.fof.h5 $$@
$(OUT_DIR)/$(1)_%/outcome.csv: OUT_T_END = 0.3
$(OUT_DIR)/$(1)_%/outcome.csv: OUT_DT = 0.05
endef
$(foreach r,full fine,$(eval $(call TH_COMMITTED_RUNS,$(r))))

$(DOCS)/outcome/threshold.csv: $(TH_DEFAULT:%=$(TH_DIR)/%/threshold.csv)
	@mkdir -p $(@D)
	{ echo "resolution,phi_sigma,v_stick,v_frag"; for f in $^; do tail -n +2 $$f | cut -d, -f1-4; done; } > $@.part
	mv $@.part $@

$(DOCS)/outcome/threshold_candidates.csv: $(TH_CANDIDATES:%=$(TH_DIR)/%/threshold.csv)
	@mkdir -p $(@D)
	{ echo "resolution,phi_sigma,v_stick,v_frag,label"; for f in $^; do tail -n +2 $$f; done; } > $@.part
	mv $@.part $@

# th_named_rows(column, files): the CSV files of rows' folders as one table,
# each line after the first file's header preceded by its folder's name.
th_named_rows = { first=1; for f in $(2); do n=$$(basename $$(dirname $$f)); \
    if [ $$first = 1 ]; then echo "$(1),$$(head -1 $$f)"; first=0; fi; \
    tail -n +2 $$f | sed "s/^/$$n,/"; done; }
# Every run of every bisection: resolution, phi_sigma, variant, speed, outcome.
$(DOCS)/outcome/threshold_runs.csv: $(patsubst %,$(TH_DIR)/%/threshold.csv,$(sort $(TH_DEFAULT) $(TH_CANDIDATES)))
	@mkdir -p $(@D)
	$(call th_named_rows,run,$(^:%/threshold.csv=%/runs.csv)) > $@.part
	mv $@.part $@

TH_ALL = $(patsubst %,$(TH_DIR)/%/threshold.csv,$(sort $(TH_DEFAULT) $(TH_CANDIDATES)))
# Each row's bodies (its start file's masses and energies), with its name.
$(DOCS)/outcome/threshold_bodies.csv: $(TH_ALL:%/threshold.csv=%/bodies.csv)
	@mkdir -p $(@D)
	$(call th_named_rows,row,$^) > $@.part
	mv $@.part $@
# The page is made from the committed tables alone (no run folder needed):
# `make -C pipelines threshold-report` rebuilds it from them as they are.
TH_TABLES := $(addprefix $(DOCS)/outcome/,threshold.csv threshold_candidates.csv threshold_runs.csv threshold_bodies.csv)
th_report = $(PY) $(ROOT)/pipelines/threshold/threshold-report.py --out $(DOCS)/outcome/threshold.md \
  --figure $(DOCS)/figures/threshold.png --notes threshold_notes.md --default $(word 1,$(TH_TABLES)) \
  --candidates $(word 2,$(TH_TABLES)) --runs $(word 3,$(TH_TABLES)) --bodies $(word 4,$(TH_TABLES)) \
  $(if $(wildcard $(DOCS)/outcome/ensemble.csv),--ensemble $(DOCS)/outcome/ensemble.csv \
    --ensemble-figure $(DOCS)/figures/threshold_probability.png --ensemble-notes ensemble_notes.md)
$(DOCS)/outcome/threshold.md: $(TH_TABLES) $(ROOT)/pipelines/threshold/threshold-report.py threshold_notes.md \
    $(wildcard $(DOCS)/outcome/ensemble.csv ensemble_notes.md)
	$(th_report)
.PHONY: threshold-report
threshold-report:
	$(th_report)
