# ==============================================================================
# The paper-reproduction sweep: Tables 2 and 3 and Figs. 1-9 of Geretshauser,
# Speith & Kley 2011 (docs/paper/README.md). Included by pipelines/Makefile.
#
#   make paper                                   # RES=quarter, the whole sweep
#   make -j2 -C pipelines paper RES=half SEEDS=3 # another resolution, 3 patterns
#   make -C pipelines paper RES=full PAPER_COMMIT=1   # the paper's resolution,
#                                                # a commit per completed run
#   make -C pipelines paper-report RES=full      # tables and figures from the
#                                                # complete runs only
#   make -C pipelines run SIGMA=0.03 V=12.5 RES=half SEED=2    # one run
#   make -C pipelines paper SCENE=scenes/small.toml RES=scene \
#        SIGMAS="0 0.05" VELOCITIES="10 20" EXTRA_SET="--set target.radius=0.03"
#
# Every run is a chain of file targets in its own folder
#   $(RUNS)/$(RES)/sigma<S>_v<V>_seed<N>/
#     grid.h5    mkgrid      (scene + resolution + EXTRA_SET + projectile.velocity)
#     clumps.h5  seedclumps  (clumps.sigma, clumps.seed; left out for sigma = 0)
#     collide.h5 collide     (run.t_end, the settle stop; always --resume)
#     fof.h5     fof
#     fourpop.h5 fourpop     (+ fourpop.txt, its table rows)
#     <stage>.log            the stage's stderr (collide: its progress lines)
# and its digest (pipelines/paper/run-digest.py: fourpop's results, the fof catalogue,
# the census, the filling factors and the final view; tens of kB)
#   $(PAPER_DOCS)/runs/sigma<S>_v<V>_seed<N>.h5
# which is committed: the tables and figures are made from the digests, so a
# fresh checkout rebuilds them without runs/. A digest that exists is final:
# its run is not redone (remove the digest to redo it).
# `make -j2` runs two collides at once, and what is done is not redone. An
# interrupted collide leaves its checkpoint (collide.checkpoint.h5) and no
# collide.h5; the next make resumes from the checkpoint. A checkpoint older
# than the collide input is stale (the input was rebuilt) and is removed.
# The tools are order-only prerequisites (| $(BIN)/...): they must exist, but
# a rebuilt binary (every commit changes the version compiled into it) does
# not make hours of runs out of date. After a change to the physics, remove
# the run folders (or make -B) to redo them.
# The tables and figures of a sweep go to $(DOCS)/paper/ (RES=full, the
# paper's resolution) or $(DOCS)/<RES>/paper/.
# ==============================================================================

# --- what to sweep (all may be given on the command line) ---------------------
SCENE      ?= scenes/paper.toml
SIGMAS     ?= 0 0.01 0.02 0.03 0.04 0.05
VELOCITIES ?= 10 12.5
SEEDS      ?= 1
RES        ?= quarter
# At the paper's resolution one run takes about an hour on two cores: one run
# at a time on both, each to at least 0.3 s (a merged body can come apart
# after 0.2 s, docs/outcome/threshold.md) and then until its census has not
# changed for 0.1 s, at most 0.6 s.
ifeq ($(RES),full)
  T_END        ?= 0.6
  SETTLE_AFTER ?= 0.3
  THREADS      ?= 2
endif
# Extra --set options for mkgrid (the scene; later stages inherit them).
EXTRA_SET  ?=
# Simulated end time (s) and the settle stop: with SETTLE = s > 0 collide stops
# once the fragment census (count, largest, second largest) has not changed
# for s simulated seconds; SETTLE= (empty) always runs to T_END.
T_END      ?= 0.3
SETTLE     ?= 0.1
# The settle stop ends no run before SETTLE_AFTER (s).
SETTLE_AFTER ?=
# Threads per collide (two runs at once on two cores with make -j2).
THREADS    ?= 1

# --- resolution: the lattice spacing and smoothing length of each RES ----------
# h = 3.75 dx throughout; R_c stays 9.75 mm (the physical clump size), the
# radii stay as in the scene. RES=scene takes the scene's own dx, h and R_c.
RES_SET_full    := --set lattice.spacing=2.6e-3  --set sph.smoothing_length=9.75e-3 --set clumps.radius=9.75e-3
RES_SET_half    := --set lattice.spacing=5.2e-3  --set sph.smoothing_length=19.5e-3 --set clumps.radius=9.75e-3
RES_SET_quarter := --set lattice.spacing=10.4e-3 --set sph.smoothing_length=39e-3   --set clumps.radius=9.75e-3
RES_SET_scene   :=
ifeq ($(filter $(RES),full half quarter scene),)
  $(error RES=$(RES): choose full, half, quarter or scene)
endif
RES_SET := $(RES_SET_$(RES))

PAPER_RUNS := $(RUNS)/$(RES)
PAPER_DOCS := $(if $(filter full,$(RES)),$(DOCS)/paper,$(DOCS)/$(RES)/paper)
DIGESTS    := $(PAPER_DOCS)/runs
# PAPER_COMMIT=1: commit each run's digest and the rebuilt tables and figures
# as the run completes (so that a stopped sweep loses nothing).
PAPER_COMMIT ?=
SEED_LIST  := $(shell seq 1 $(SEEDS))

# run_dir(sigma, v0, seed): the folder of one run.
run_dir = $(PAPER_RUNS)/sigma$(1)_v$(2)_seed$(3)
# is_zero(sigma): non-empty when sigma is 0 (0, 0.0, 0.00 ...).
is_zero = $(filter 0,$(shell echo '$(1)' | awk '{print ($$1 == 0) ? 0 : 1}'))
# The clump pattern does nothing at sigma = 0: that run is made with seed 1 only.
run_seeds = $(if $(call is_zero,$(1)),1,$(SEED_LIST))

# Every run of the sweep: one folder per (sigma, v0, seed).
PAPER_RUN_DIRS := $(foreach s,$(SIGMAS),$(foreach v,$(VELOCITIES),$(foreach n,$(call run_seeds,$(s)),$(call run_dir,$(s),$(v),$(n)))))
digest_of       = $(DIGESTS)/$(notdir $(1)).h5
PAPER_DIGESTS  := $(foreach d,$(PAPER_RUN_DIRS),$(call digest_of,$(d)))
DONE_DIGESTS   := $(wildcard $(PAPER_DIGESTS))
MISSING_RUNS   := $(notdir $(basename $(filter-out $(DONE_DIGESTS),$(PAPER_DIGESTS))))

# Run a stage with its stderr in a log; on failure show the log's tail.
# $(1): the log file, $(2): the command.
logged = $(2) 2> $(1) || { echo "failed; the end of $(1):" >&2; tail -n 5 $(1) >&2; exit 1; }
# The same, appending: collide's log keeps every attempt of an interrupted run.
logged_append = $(2) 2>> $(1) || { echo "failed; the end of $(1):" >&2; tail -n 5 $(1) >&2; exit 1; }
# The same for collide, behind LAUNCH or as a batch job with SUBMIT (pipelines/Makefile);
# $(3), $(4): its output and input (a job finds its output newer: nothing to do).
logged_job = $(call as_job,$(patsubst %/,%,$(dir $(1))),$(2) 2>> $(1),$(3),$(4)) || { echo "failed; the end of $(1):" >&2; tail -n 5 $(1) >&2; exit 1; }

# --- the rules of one run: a template, instantiated per (sigma, v0, seed) --------
# $(1) sigma, $(2) v0, $(3) seed. $$ defers to the recipe's execution.
define PAPER_RUN
$(call run_dir,$(1),$(2),$(3))/grid.h5: $(SCENE) | $(BIN)/mkgrid
	@mkdir -p $$(@D)
	$$(call logged,$$(@D)/mkgrid.log,$(BIN)/mkgrid --force --quiet --config $(SCENE) $(RES_SET) $(EXTRA_SET) --set projectile.velocity=$(2) -o $$@)

# The collide input: the clumpy bodies, or for sigma = 0 the lattice itself.
$(call run_dir,$(1),$(2),$(3))/clumps.h5: $(call run_dir,$(1),$(2),$(3))/grid.h5 | $(BIN)/seedclumps
	$$(call logged,$$(@D)/seedclumps.log,$(BIN)/seedclumps --force --quiet $$< -o $$@ --set clumps.sigma=$(1) --set clumps.seed=$(3) > $$(@D)/seedclumps.txt)

$(call run_dir,$(1),$(2),$(3))/collide.h5: $(call run_dir,$(1),$(2),$(3))/$(if $(call is_zero,$(1)),grid.h5,clumps.h5) | $(BIN)/collide
	@if [ -e $$(@D)/collide.checkpoint.h5 ] && [ $$(@D)/collide.checkpoint.h5 -ot $$< ]; then \
	  echo "removing the stale checkpoint $$(@D)/collide.checkpoint.h5"; rm -f $$(@D)/collide.checkpoint.h5; fi
	$$(call logged_job,$$(@D)/collide.log,OMP_NUM_THREADS=$(THREADS) $$(LAUNCH) $(BIN)/collide --force --resume $$< -o $$@ \
	  --set run.t_end=$(T_END) $(if $(SETTLE),--set run.stop_when_settled=true --set run.settle_time=$(SETTLE)) \
	  $(if $(SETTLE_AFTER),--set run.settle_after=$(SETTLE_AFTER)) > $$(@D)/collide.txt,$$@,$$<)
	@cat $$(@D)/collide.txt

$(call run_dir,$(1),$(2),$(3))/fof.h5: $(call run_dir,$(1),$(2),$(3))/collide.h5 | $(BIN)/fof
	$$(call logged,$$(@D)/fof.log,$(BIN)/fof --force --quiet $$< -o $$@)

$(call run_dir,$(1),$(2),$(3))/fourpop.h5: $(call run_dir,$(1),$(2),$(3))/fof.h5 | $(BIN)/fourpop
	$$(call logged,$$(@D)/fourpop.log,$(BIN)/fourpop --force --quiet $$< -o $$@ > $$(@D)/fourpop.txt)
endef

# The digest of a run: made when it is missing, from the run's files, and
# then (PAPER_COMMIT=1) committed with the rebuilt tables and figures. A
# digest that exists has no prerequisites, so a fresh checkout does not
# redo its run.
define PAPER_DIGEST
$(call digest_of,$(1)): $(1)/fourpop.h5 $(ROOT)/pipelines/paper/run-digest.py
	@mkdir -p $$(@D)
	$(PY) $(ROOT)/pipelines/paper/run-digest.py $(1) $$@
	$(if $(PAPER_COMMIT),flock $(PAPER_RUNS)/.commit.lock $(MAKE) --no-print-directory paper-commit RUN_DIGEST=$$@)
endef

$(foreach s,$(SIGMAS),$(foreach v,$(VELOCITIES),$(foreach n,$(call run_seeds,$(s)),$(eval $(call PAPER_RUN,$(s),$(v),$(n))))))
$(foreach d,$(PAPER_RUN_DIRS),$(if $(wildcard $(call digest_of,$(d))),,$(eval $(call PAPER_DIGEST,$(d)))))

# --- the report: tables, figures, page ------------------------------------------
PAPER_VALUES := paper/paper_values.csv
# The command line that made the sweep, for the page.
PAPER_CMD    := make$(if $(filter full,$(RES)),, -j2) paper RES=$(RES) SEEDS=$(SEEDS) T_END=$(T_END) SETTLE=$(SETTLE)$(if $(SETTLE_AFTER), SETTLE_AFTER=$(SETTLE_AFTER))$(if $(filter-out scenes/paper.toml,$(SCENE)), SCENE=$(SCENE))$(if $(EXTRA_SET), EXTRA_SET='$(EXTRA_SET)') SIGMAS='$(SIGMAS)' VELOCITIES='$(VELOCITIES)'

.PHONY: paper paper-runs paper-report paper-commit run
# paper: every run of the sweep (those without a digest), then the report.
paper: $(PAPER_DIGESTS)
	@$(MAKE) --no-print-directory paper-report
paper-runs: $(PAPER_DIGESTS)

# The page embeds the figure notes (figures.md) that paper-figures.py writes.
# Remarks on the runs of one resolution, written by hand, go in paper/notes_<RES>.md.
# The report reads the digests that exist and names the runs still missing;
# it is remade every time (it is quick).
PAPER_NOTES  := paper/notes_$(RES).md
paper-report:
	@mkdir -p $(PAPER_DOCS)
	$(PY) $(ROOT)/pipelines/paper/paper-figures.py --paper $(PAPER_VALUES) --out $(PAPER_DOCS) --res $(RES) \
	  --runs $(DONE_DIGESTS)
	$(PY) $(ROOT)/pipelines/paper/paper-tables.py --paper $(PAPER_VALUES) --out $(PAPER_DOCS) --res $(RES) \
	  --t-end $(T_END) --settle '$(SETTLE)' --settle-after '$(SETTLE_AFTER)' --command "$(PAPER_CMD)" \
	  --notes $(PAPER_NOTES) --runs $(DONE_DIGESTS) --missing $(MISSING_RUNS)
	@if [ -n "$(strip $(MISSING_RUNS))" ]; then echo "paper: runs not yet complete: $(MISSING_RUNS)"; fi

# One run's digest and the rebuilt report in one commit of those paths only.
paper-commit:
	@$(MAKE) --no-print-directory paper-report
	git add $(RUN_DIGEST) $(PAPER_DOCS)
	git commit -q -m "paper sweep, $(RES) resolution: run $(notdir $(basename $(RUN_DIGEST))) complete \
	  (digest, tables and figures rebuilt)" -- $(RUN_DIGEST) $(PAPER_DOCS)

# One chosen run: make -C pipelines run SIGMA=0.03 V=12.5 RES=half SEED=2
SIGMA ?= 0.03
V     ?= 10
SEED  ?= 1
ifneq ($(filter run,$(MAKECMDGOALS)),)
  $(if $(filter $(call run_dir,$(SIGMA),$(V),$(SEED)),$(PAPER_RUN_DIRS)),,$(eval $(call PAPER_RUN,$(SIGMA),$(V),$(SEED))))
endif
run: $(call run_dir,$(SIGMA),$(V),$(SEED))/fourpop.h5
	@cat $(<D)/fourpop.txt
