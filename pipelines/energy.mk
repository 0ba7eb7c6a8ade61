# ==============================================================================
# The energy ledger of homogeneous and clumpy collisions (docs/outcome/energy.md):
# where the impact energy goes under each damping, measured by collide's
# ledger (docs/collide.md, "The energy ledger"). A case is
# <res>_s<phi_sigma>_<variant>_v<speed>; the variants are threshold.mk's
# (th_set_<variant>). Each run is kept in runs/energy/ and resumable; its
# ledger and outcome (a few kB) are committed in docs/outcome/energy/. LAUNCH
# and SUBMIT as for the other sweeps (pipelines/Makefile).
#   make -C pipelines energy
#   make -C pipelines ../docs/outcome/energy/half_s0_default_v13/ledger.csv
# ==============================================================================

EN_DIR    := $(RUNS)/energy
EN_DOC    := $(DOCS)/outcome/energy
# The default and the viscosity everywhere (noswitch) are measured on the
# dissipation runs (dissipation.mk: 14 and 19 m/s, docs/outcome/dissipation.md);
# here the energy-consistent formulation (consistent) at the default's 14 m/s
# and the group scene (group: the viscosity everywhere and miluphcuda's
# conventions) at noswitch's 19 m/s, homogeneous and phi_sigma 0.05.
# At quarter resolution (a minute a run), each formulation of the threshold
# screens at one speed between its homogeneous and its clumpy threshold
# (threshold_candidates.csv): the default and the consistent pair at 16 m/s,
# the time-dependent viscosity alone (mm) at 15 m/s and with the consistent
# weights at 18 m/s, times Balsara's factor (mmbalsara) at 14 m/s and with
# the consistent weights at 15 m/s.
EN_QUARTER := $(foreach c,default_v16 consistent_v16 mm_v15 mmconsistent_v18 mmbalsara_v14 mmbconsistent_v15,\
                quarter_s0_$(c) quarter_s0.05_$(c))
# At half resolution as well the pair mmbalsara / mmbconsistent at 14 m/s
# (mmbalsara: 14/15 m/s homogeneous, 13/14 m/s at phi_sigma 0.05).
EN_HALF_MM := half_s0_mmbalsara_v14 half_s0.05_mmbalsara_v14 half_s0_mmbconsistent_v14 half_s0.05_mmbconsistent_v14
# The residual against the time step: the default's pair at 16 m/s and
# mmbalsara's at 14 m/s again with the step factors (integrator.courant =
# integrator.force_factor) halved and quartered, 0.15 and 0.075 against the
# default's 0.3. What changes with the step is the time integration's share
# of energy_residual; what stays is the discretisation's.
th_set_dt0.15      := --set integrator.courant=0.15 --set integrator.force_factor=0.15
th_set_dt0.075     := --set integrator.courant=0.075 --set integrator.force_factor=0.075
th_set_mmbdt0.15   := $(th_set_mmbalsara) $(th_set_dt0.15)
th_set_mmbdt0.075  := $(th_set_mmbalsara) $(th_set_dt0.075)
EN_DT := $(foreach s,0 0.05,quarter_s$(s)_dt0.15_v16 quarter_s$(s)_dt0.075_v16 quarter_s$(s)_mmbdt0.15_v14 quarter_s$(s)_mmbdt0.075_v14)
# The residual against the resolution: the default, homogeneous, at 11 m/s
# to 0.3 s at quarter and half resolution; at the paper's resolution and
# finer (dx 2.0 mm) the ledgers of the outcome runs at 11 m/s of the full and
# fine threshold rows (outcome.mk; half an hour and an hour on two cores),
# adopted rather than run again (EN_ADOPT below).
EN_RESLADDER := quarter_s0_default_v11 half_s0_default_v11
en_args_half_s0_default_v11 := --t-end 0.3
EN_CASES  ?= half_s0_consistent_v14 half_s0.05_consistent_v14 half_s0_group_v19 half_s0.05_group_v19 $(EN_QUARTER) \
             $(EN_HALF_MM) $(EN_DT) $(EN_RESLADDER)
EN_LEDGERS := $(EN_CASES:%=$(EN_DOC)/%/ledger.csv)

en_word = $(word $(2),$(subst _, ,$(1)))
# en_case(case): energy.py's arguments of a case <res>_s<phi_sigma>_<variant>_v<speed>;
# en_commit(case): its digest copied into docs/.
en_case = --res $(call en_word,$(1),1) --sigma $(patsubst s%,%,$(call en_word,$(1),2)) \
  --v $(patsubst v%,%,$(call en_word,$(1),4)) --label $(call en_word,$(1),3) --work $(EN_DIR)/$(1)
en_commit = mkdir -p $(EN_DOC)/$(1) && cp $(EN_DIR)/$(1)/outcome.csv $(EN_DIR)/$(1)/ledger.csv $(EN_DOC)/$(1)/
define EN_RUN
$(EN_DOC)/$(1)/ledger.csv: $(BIN)/mkgrid $(BIN)/seedclumps $(BIN)/collide $(BIN)/fof $(BIN)/fourpop $(ROOT)/pipelines/energy/energy.py
	$(call as_job,$(EN_DIR)/$(1),$(LAUNCH) $(PY) $(ROOT)/pipelines/energy/energy.py run --bin $(BIN) --scene scenes/paper.toml \
	  $(call en_case,$(1)) \
	  $(th_set_$(call en_word,$(1),3)) $(en_args_$(1)))
	$(call en_commit,$(1))
endef
$(foreach c,$(EN_CASES),$(eval $(call EN_RUN,$(c))))
# EN_ADOPT(case, outcome run): the ledger of an outcome run (outcome.mk).
define EN_ADOPT
$(EN_DOC)/$(1)/ledger.csv: $(OUT_DIR)/$(2)/outcome.csv $(ROOT)/pipelines/energy/energy.py
	$(PY) $(ROOT)/pipelines/energy/energy.py adopt --bin $(BIN) --final $(OUT_DIR)/$(2)/final.h5 \
	  $(call en_case,$(1))
	$(call en_commit,$(1))
endef
# (At full resolution the 11 m/s run is the lagged row's: the default's
# switch is the lagged one since d2aab28, the same bits.)
$(eval $(call EN_ADOPT,full_s0_default_v11,full_v11_lagged))
$(eval $(call EN_ADOPT,fine_s0_default_v11,fine_v11_default))
EN_LEDGERS += $(EN_DOC)/full_s0_default_v11/ledger.csv $(EN_DOC)/fine_s0_default_v11/ledger.csv

.PHONY: energy energy-report
energy: $(EN_LEDGERS)
	@$(MAKE) --no-print-directory energy-report
# The page from the committed ledgers alone (no run needed).
energy-report:
	$(PY) $(ROOT)/pipelines/energy/energy.py report --digests $(EN_DOC) --out $(DOCS)/outcome/energy.md \
	  --figures $(DOCS)/figures/energy --head energy_preface.md --notes energy_notes.md
