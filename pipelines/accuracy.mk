# ==============================================================================
# Error against run time (docs/accuracy.md), included from pipelines/Makefile.
#
#   make -j2 accuracy        # from the top level; runs in $(RUNS)/accuracy
#
# For each validation scene with a known answer, a ladder of resolutions
# (dx, at one time-step factor ACC_F_SPACE) and a ladder of time-step
# factors (integrator.courant = integrator.force_factor = f, at one dx).
# One run is a chain of file targets named by scene, dx and factor:
#   <scene>_<dx>_grid.h5 (mkgrid), <scene>_<dx>_in.h5 (the prepared input),
#   <scene>_<dx>_<f>_out.h5 (collide, 1 thread), <scene>_<dx>_<f>.json
#   (accuracy.py measure: the scene's quantities, steps, /run/wall_seconds).
# accuracy.py report fits the orders and writes the page and the figures.
# The tools are order-only prerequisites: a relinked binary does not make
# the runs out of date; remove runs/accuracy to rerun with a changed collide.
# ==============================================================================

ACC_DIR     := $(RUNS)/accuracy
ACC         := accuracy
APY         := $(PY) $(ACC)/accuracy.py
ACC_THREADS ?= 1
ACC_F_SPACE := 0.2
ACC_FACTORS := 0.4 0.2 0.1 0.05
# collide's time-step options for a factor
acc_f = --set integrator.courant=$(1) --set integrator.force_factor=$(1)
# the runs of a scene: $(1) the dx ladder, $(2) the dx of the time-step ladder
acc_pairs = $(sort $(foreach d,$(1),$(d)_$(ACC_F_SPACE)) $(foreach f,$(ACC_FACTORS),$(2)_$(f)))
# the same with the dx ladder at a second factor $(3) as well
acc_pairs2 = $(sort $(call acc_pairs,$(1),$(2)) $(foreach d,$(1),$(d)_$(3)))
acc_dx = $(word 1,$(subst _, ,$(1)))
acc_fac = $(word 2,$(subst _, ,$(1)))

# --- the ladders ------------------------------------------------------------------
# (c) the P pulse of validation/wave.toml (alpha = beta = 0), h = 3.75 dx
ACC_WAVE_DX  := 5e-3 4e-3 3e-3 2e-3
ACC_WAVE_TDX := 4e-3
# the P wave's dx ladder also at the finest factor: its temporal error at 0.2
# is large enough to shift the spatial slope
ACC_WAVE_FS2 := 0.05
# (e) compaction, validation/compaction.toml to 20 ms; the x size is
# 40 mm + 2 h, so the gap between the (h-thick) pistons is 40 mm at every dx
ACC_COMP_DX  := 5.2e-3 3.9e-3 2.6e-3
ACC_COMP_TDX := 5.2e-3
ACC_COMP_T   := 0.02
# (d) the rubber rings with artificial stress, h = 3 dx as in validation/rings.toml
ACC_RINGS_DX  := 3.333e-3 2.5e-3 2e-3
ACC_RINGS_TDX := 3.333e-3
# a rotating elastic sphere (accuracy/spin.toml), one rotation, h = 3.75 dx;
# spin0 is the same with shear_modulus = 0 (central pair forces only)
ACC_SPIN_DX   := 5e-3 4e-3 3e-3
ACC_SPIN_TDX  := 5e-3
ACC_SPIN_OMEGA := 700
# the paper's collision at 12.5 m/s, phi_sigma = 0.03 (seed 1), to 40 ms,
# h = 3.75 dx, R_c = 9.75 mm; 10.4 mm is the sweep's quarter resolution
ACC_COLL_DX  := 15.6e-3 13e-3 10.4e-3 7.8e-3
ACC_COLL_TDX := 15.6e-3
ACC_COLL_T   := 0.04

# the same collision with Heun's scheme, the former default (with the
# switch's own pass, which Heun needs), with the square-root limiter (a
# radial return onto the yield surface), and with Balsara's switch from a
# pass of its own on the current velocities (sph.av_switch = balsara, the
# default until the sweep of docs/paper/ was complete) instead of lagged by
# one step, and with the pair loop in single precision (sph.pair_precision
# = single, docs/performance.md): their time-step ladders only, against the
# default's
ACC_COLL_VARIANTS := collisionheun collisionsqrt collisionbalsara collisionsingle
acc_opt_collisionsingle  := --set sph.pair_precision=single
acc_opt_collisionheun    := --set integrator.scheme=heun --set sph.av_switch=balsara
acc_opt_collisionsqrt    := --set material.yield_limiter=sqrt
acc_opt_collisionbalsara := --set sph.av_switch=balsara
ACC_SCENES := wave compaction rings spin spin0 collision $(ACC_COLL_VARIANTS)
ACC_PAIRS_wave       := $(call acc_pairs2,$(ACC_WAVE_DX),$(ACC_WAVE_TDX),$(ACC_WAVE_FS2))
ACC_PAIRS_compaction := $(call acc_pairs,$(ACC_COMP_DX),$(ACC_COMP_TDX))
ACC_PAIRS_rings      := $(call acc_pairs,$(ACC_RINGS_DX),$(ACC_RINGS_TDX))
ACC_PAIRS_spin       := $(call acc_pairs,$(ACC_SPIN_DX),$(ACC_SPIN_TDX))
ACC_PAIRS_spin0      := $(foreach f,$(ACC_FACTORS),$(ACC_SPIN_TDX)_$(f))
ACC_PAIRS_collision  := $(call acc_pairs,$(ACC_COLL_DX),$(ACC_COLL_TDX))
$(foreach v,$(ACC_COLL_VARIANTS),$(eval ACC_PAIRS_$(v) := $(call acc_pairs,$(ACC_COLL_TDX),$(ACC_COLL_TDX))))
ACC_JSON := $(foreach s,$(ACC_SCENES),$(foreach p,$(ACC_PAIRS_$(s)),$(ACC_DIR)/$(s)_$(p).json))

ACC_FIGS := $(filter-out %_spin0.png,$(ACC_SCENES:%=$(DOCS)/figures/accuracy_%.png)) $(DOCS)/figures/accuracy_spin0.png

.PHONY: accuracy accuracy-runs
accuracy: $(DOCS)/accuracy.md
accuracy-runs: $(ACC_JSON)

$(DOCS)/accuracy.md $(ACC_FIGS) &: $(ACC_JSON) $(ACC)/accuracy.py $(ACC)/head.md $(ACC)/notes.md
	$(APY) report $(ACC_JSON) --figures $(DOCS)/figures --head $(ACC)/head.md --notes $(ACC)/notes.md \
	  --json $(ACC_DIR)/orders.json.part -o $(DOCS)/accuracy.md
	mv $(ACC_DIR)/orders.json.part $(ACC_DIR)/orders.json

# --- the inputs, one per scene and dx ---------------------------------------------
# $(1) dx
define ACC_GRIDS
$(ACC_DIR)/wave_$(1)_in.h5: $(VAL)/wave.toml | $(BIN)/mkgrid
	@mkdir -p $$(@D)
	$(BIN)/mkgrid --force --quiet --config $$< --set lattice.spacing=$(1) \
	  --set sph.smoothing_length=$$$$(awk 'BEGIN{print 3.75*$(1)}') -o $(ACC_DIR)/wave_$(1)_grid.h5
	$(VPY) wave-init $(ACC_DIR)/wave_$(1)_grid.h5 -o $$@ --width 15e-3 --start 3 > /dev/null

$(ACC_DIR)/compaction_$(1)_in.h5: $(VAL)/compaction.toml | $(BIN)/mkgrid
	@mkdir -p $$(@D)
	$(BIN)/mkgrid --force --quiet --config $$< --set lattice.spacing=$(1) \
	  --set sph.smoothing_length=$$$$(awk 'BEGIN{print 3.75*$(1)}') \
	  --set "box.size=[$$$$(awk 'BEGIN{print 0.04+7.5*$(1)}'),0.08,0.08]" \
	  --set run.t_end=$(ACC_COMP_T) --set "run.snapshots=[]" -o $$@

$(ACC_DIR)/rings_$(1)_in.h5: $(VAL)/rings.toml | $(BIN)/mkgrid
	@mkdir -p $$(@D)
	$(BIN)/mkgrid --force --quiet --config $$< --set lattice.spacing=$(1) \
	  --set sph.smoothing_length=$$$$(awk 'BEGIN{print 3*$(1)}') --set "run.snapshots=[]" -o $$@

$(ACC_DIR)/spin_$(1)_in.h5: $(ACC)/spin.toml | $(ACC)/accuracy.py $(BIN)/mkgrid
	@mkdir -p $$(@D)
	$(BIN)/mkgrid --force --quiet --config $$< --set lattice.spacing=$(1) \
	  --set sph.smoothing_length=$$$$(awk 'BEGIN{print 3.75*$(1)}') -o $(ACC_DIR)/spin_$(1)_grid.h5
	$(APY) spin-init $(ACC_DIR)/spin_$(1)_grid.h5 -o $$@ --omega $(ACC_SPIN_OMEGA) > /dev/null

$(ACC_DIR)/spin0_$(1)_in.h5: $(ACC)/spin.toml | $(ACC)/accuracy.py $(BIN)/mkgrid
	@mkdir -p $$(@D)
	$(BIN)/mkgrid --force --quiet --config $$< --set lattice.spacing=$(1) --set material.shear_modulus=0 \
	  --set sph.smoothing_length=$$$$(awk 'BEGIN{print 3.75*$(1)}') -o $(ACC_DIR)/spin0_$(1)_grid.h5
	$(APY) spin-init $(ACC_DIR)/spin0_$(1)_grid.h5 -o $$@ --omega $(ACC_SPIN_OMEGA) > /dev/null

$(ACC_DIR)/collision_$(1)_in.h5: scenes/paper.toml | $(BIN)/mkgrid $(BIN)/seedclumps
	@mkdir -p $$(@D)
	$(BIN)/mkgrid --force --quiet --config $$< --set lattice.spacing=$(1) \
	  --set sph.smoothing_length=$$$$(awk 'BEGIN{print 3.75*$(1)}') --set clumps.radius=9.75e-3 \
	  --set projectile.velocity=12.5 -o $(ACC_DIR)/collision_$(1)_grid.h5
	$(BIN)/seedclumps --force --quiet $(ACC_DIR)/collision_$(1)_grid.h5 -o $$@ --set clumps.sigma=0.03 --set clumps.seed=1 > /dev/null
endef
ACC_ALL_DX := $(sort $(ACC_WAVE_DX) $(ACC_COMP_DX) $(ACC_RINGS_DX) $(ACC_SPIN_DX) $(ACC_COLL_DX))
$(foreach d,$(ACC_ALL_DX),$(eval $(call ACC_GRIDS,$(d))))

# --- one run: collide, then the measurement ----------------------------------------
# $(1) scene, $(2) dx, $(3) factor, $(4) extra collide options, $(5) measure options
define ACC_RUN
$(ACC_DIR)/$(1)_$(2)_$(3)_out.h5: $(ACC_DIR)/$(1)_$(2)_in.h5 | $(BIN)/collide
	OMP_NUM_THREADS=$(ACC_THREADS) $(BIN)/collide --force --quiet $$< -o $$@ $(call acc_f,$(3)) $(4)

$(ACC_DIR)/$(1)_$(2)_$(3).json: $(ACC_DIR)/$(1)_$(2)_$(3)_out.h5 $(ACC)/accuracy.py
	$(APY) measure $(1) $$< --input $(ACC_DIR)/$(1)_$(2)_in.h5 $(5) --json $$@
endef
acc_base = $(ACC_DIR)/$(1)_$(2)_$(3)_out
$(foreach p,$(ACC_PAIRS_wave),$(eval $(call ACC_RUN,wave,$(call acc_dx,$(p)),$(call acc_fac,$(p)),,\
  --snapshots $(call acc_base,wave,$(call acc_dx,$(p)),$(call acc_fac,$(p))).snap00?.h5)))
$(foreach p,$(ACC_PAIRS_compaction),$(eval $(call ACC_RUN,compaction,$(call acc_dx,$(p)),$(call acc_fac,$(p)))))
$(foreach p,$(ACC_PAIRS_rings),$(eval $(call ACC_RUN,rings,$(call acc_dx,$(p)),$(call acc_fac,$(p)))))
$(foreach p,$(ACC_PAIRS_spin),$(eval $(call ACC_RUN,spin,$(call acc_dx,$(p)),$(call acc_fac,$(p)))))
$(foreach p,$(ACC_PAIRS_spin0),$(eval $(call ACC_RUN,spin0,$(call acc_dx,$(p)),$(call acc_fac,$(p)))))

# the collision and its variants: fof and fourpop after collide, all from
# collision_<dx>_in.h5. $(1) scene, $(2) dx, $(3) factor, $(4) collide options
define ACC_COLL_RUN
$(ACC_DIR)/$(1)_$(2)_$(3)_out.h5: $(ACC_DIR)/collision_$(2)_in.h5 | $(BIN)/collide $(BIN)/fof $(BIN)/fourpop
	OMP_NUM_THREADS=$(ACC_THREADS) $(BIN)/collide --force --quiet $$< -o $$@ $(call acc_f,$(3)) --set run.t_end=$(ACC_COLL_T) \
	  $(4) > /dev/null
	$(BIN)/fof --force --quiet $$@ -o $(ACC_DIR)/$(1)_$(2)_$(3)_fof.h5
	$(BIN)/fourpop --force --quiet $(ACC_DIR)/$(1)_$(2)_$(3)_fof.h5 -o $(ACC_DIR)/$(1)_$(2)_$(3)_fourpop.h5 > /dev/null

$(ACC_DIR)/$(1)_$(2)_$(3).json: $(ACC_DIR)/$(1)_$(2)_$(3)_out.h5 $(ACC)/accuracy.py
	$(APY) measure $(1) $$< --input $(ACC_DIR)/collision_$(2)_in.h5 \
	  --fourpop $(ACC_DIR)/$(1)_$(2)_$(3)_fourpop.h5 --json $$@
endef
$(foreach p,$(ACC_PAIRS_collision),$(eval $(call ACC_COLL_RUN,collision,$(call acc_dx,$(p)),$(call acc_fac,$(p)),)))
$(foreach v,$(ACC_COLL_VARIANTS),$(foreach p,$(ACC_PAIRS_$(v)),\
  $(eval $(call ACC_COLL_RUN,$(v),$(call acc_dx,$(p)),$(call acc_fac,$(p)),$(acc_opt_$(v))))))
