# ==============================================================================
# Where the impact energy goes in homogeneous and clumpy bodies
# (docs/outcome/dissipation.md): at half resolution and 14 m/s the default
# model's homogeneous bodies fragment and its clumpy ones (phi_sigma 0.05,
# seed 1) stick (docs/outcome/threshold.csv). Each run to 0.2 s, as the
# threshold runs, with snapshots through the compression; the analysis
# measures the internal kinetic energy, div v and curl v, Balsara's factor,
# the compaction and the yielded fraction at each snapshot.
#   make -C pipelines dissipation
# ==============================================================================

DIS_DIR   := $(RUNS)/dissipation
# RES_vV_sSIGMA[_VARIANT]: the default at 14 m/s, and the former default with
# the viscosity everywhere (noswitch) at 19 m/s, where its homogeneous body
# sticks and its clumpy one fragments (threshold rows 21/22 and 16/17 m/s).
DIS_RUNS  := half_v14_s0 half_v14_s0.05 half_v19_s0_noswitch half_v19_s0.05_noswitch
DIS_SNAPS := [0.0025,0.005,0.01,0.02,0.05,0.1]

.PHONY: dissipation
dissipation: $(DOCS)/outcome/dissipation.md

# One run: mkgrid [+ seedclumps] -> start.h5, collide (resumable). The tools
# are order-only, as for the outcome runs.
$(DIS_DIR)/%/final.h5: | $(BIN)/mkgrid $(BIN)/seedclumps $(BIN)/collide
	@mkdir -p $(@D)
	$(eval parts := $(subst _, ,$*))
	$(eval res := $(word 1,$(parts)))
	$(eval vel := $(patsubst v%,%,$(word 2,$(parts))))
	$(eval sig := $(patsubst s%,%,$(word 3,$(parts))))
	$(eval var := $(word 4,$(parts)))
	test -f $(@D)/grid.h5 || $(BIN)/mkgrid --quiet --config scenes/paper.toml $(res_set_$(res)) \
	  --set projectile.velocity=$(vel) $(var_set_$(var)) -o $(@D)/grid.h5
	test -f $(@D)/start.h5 || { if [ "$(sig)" = 0 ]; then cp $(@D)/grid.h5 $(@D)/start.h5; else \
	  $(BIN)/seedclumps --quiet $(@D)/grid.h5 -o $(@D)/start.h5 --set clumps.sigma=$(sig) --set clumps.seed=1 > /dev/null; fi; }
	$(BIN)/collide --quiet --resume --force $(@D)/start.h5 -o $@ \
	  --set run.t_end=0.2 --set 'run.snapshots=$(DIS_SNAPS)' 2> $(@D)/collide.log

$(DOCS)/outcome/dissipation.md: $(foreach r,$(DIS_RUNS),$(DIS_DIR)/$(r)/final.h5) $(ROOT)/pipelines/dissipation/dissipation.py dissipation_notes.md
	$(PY) $(ROOT)/pipelines/dissipation/dissipation.py --bin $(BIN) --csv $(DOCS)/outcome/dissipation.csv --md $@ --notes dissipation_notes.md \
	  $(foreach r,$(DIS_RUNS),$(r)=$(DIS_DIR)/$(r))
