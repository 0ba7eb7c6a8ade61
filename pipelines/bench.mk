# ==============================================================================
# Benchmarks (docs/performance.md): collide's force evaluation and step on the
# paper scene (290,000 particles), on 1 and 2 threads, and on the half- and
# quarter-resolution scenes; the raw numbers go to docs/bench/*.txt.
#   make bench            (about ten minutes; run it on an otherwise idle machine)
#
# docs/bench/step.md sets, in one run on the paper scene and two threads, the
# step of the baseline collide (BENCH_BASELINE: Heun's two force evaluations
# and the pair loop before the leapfrog; built from that commit into
# build/baseline/ and run on that commit's own paper scene, which has no
# Balsara switch) beside today's: Heun (with the switch's own pass), the
# leapfrog without the switch, the default (the leapfrog with Balsara's switch
# lagged by one step: no pass of its own), the switch with its own pass
# (sph.av_switch = balsara, the default until the sweep of docs/paper/ was
# complete), and the plain gather micro-kernel of the same pair physics
# (bench/pairkernel.cpp), and the default with the pair loop in single
# precision (sph.pair_precision = single); then BENCH_PAIRS alternated runs
# of the baseline, the default and the single-precision loop, with their
# median speed-ups and interactions/s.
# ==============================================================================

BENCH_DIR      ?= $(DOCS)/bench
BENCH_STEPS    ?= 3
BENCH_PAIRS    ?= 5
BENCH_BASELINE ?= 3406b4c
# What the baseline runs (its row's label) and its passes over the
# neighbours a step; another baseline, e.g. the default before the energy
# ledger, into its own folder:
#   make bench BENCH_BASELINE=fa2c2ac BENCH_DIR=../docs/bench/fa2c2ac BENCH_PASSES=1 \
#     BENCH_NOTE="the default before the energy ledger: leapfrog, lagged switch"
BENCH_NOTE     ?= Heun, the pair loop before; no switch
BENCH_PASSES   ?= 2
BENCH_BASE_DIR := $(ROOT)/build/baseline/$(BENCH_BASELINE)
BENCH_FILES := $(BENCH_DIR)/sphbench_full_t1.txt $(BENCH_DIR)/sphbench_full_t2.txt \
               $(BENCH_DIR)/sphbench_half_t2.txt $(BENCH_DIR)/sphbench_quarter_t2.txt

.PHONY: bench
bench: $(BENCH_FILES) $(BENCH_DIR)/step.md
	@cat $^

# The header of a raw benchmark file: the command, the date, the load.
bench_head = echo "command	$(1)"; echo "date	$$(date -u +%Y-%m-%dT%H:%M:%SZ)"; \
             echo "load_average	$$(cut -d' ' -f1-3 /proc/loadavg)"

$(BENCH_DIR)/sphbench_%.txt: $(BIN)/sphbench scenes/paper.toml
	@mkdir -p $(@D)
	$(eval parts := $(subst _, ,$*))
	$(eval res := $(word 1,$(parts)))
	$(eval thr := $(patsubst t%,%,$(word 2,$(parts))))
	{ $(call bench_head,OMP_NUM_THREADS=$(thr) bin/sphbench --config pipelines/scenes/paper.toml $(res_set_$(res)) --steps $(BENCH_STEPS)); \
	  OMP_NUM_THREADS=$(thr) $(BIN)/sphbench --config scenes/paper.toml $(res_set_$(res)) --steps $(BENCH_STEPS); } > $@.part
	mv $@.part $@

# A former sphbench, built from its commit's own sources.
$(ROOT)/build/baseline/%/bin/sphbench:
	rm -rf $(ROOT)/build/baseline/$* && mkdir -p $(ROOT)/build/baseline/$*
	git -C $(ROOT) archive $* | tar -x -C $(ROOT)/build/baseline/$*
	$(MAKE) -C $(ROOT)/build/baseline/$* -j2 VERSION=$* bin/sphbench

$(ROOT)/build/bench/pairkernel: bench/pairkernel.cpp
	@mkdir -p $(@D)
	$(CXX) -O3 -march=native -fopenmp -std=c++17 $< -o $@

# One run, back to back on the same machine: baseline, Heun, the
# leapfrog without the switch, the default (lagged switch), the switch's own
# pass, single precision, kernel; then BENCH_PAIRS alternated pairs of the
# baseline and the default (and the single-precision loop), whose median ratio is the speed-up that the machine's drift
# (10 to 30 % between runs minutes apart) disturbs least.
$(BENCH_DIR)/step_raw.txt: $(BIN)/sphbench $(BENCH_BASE_DIR)/bin/sphbench \
                           $(ROOT)/build/bench/pairkernel scenes/paper.toml
	@mkdir -p $(@D)
	{ $(call bench_head,make bench (baseline $(BENCH_BASELINE), 2 threads)); \
	  echo "== baseline"; OMP_NUM_THREADS=2 $(BENCH_BASE_DIR)/bin/sphbench --config $(BENCH_BASE_DIR)/pipelines/scenes/paper.toml --steps $(BENCH_STEPS); \
	  echo "== heun"; OMP_NUM_THREADS=2 $(BIN)/sphbench --config scenes/paper.toml --steps $(BENCH_STEPS) --set integrator.scheme=heun --set sph.av_switch=balsara; \
	  echo "== noswitch"; OMP_NUM_THREADS=2 $(BIN)/sphbench --config scenes/paper.toml --steps $(BENCH_STEPS) --set sph.av_switch=none; \
	  echo "== default"; OMP_NUM_THREADS=2 $(BIN)/sphbench --config scenes/paper.toml --steps $(BENCH_STEPS); \
	  echo "== balsara"; OMP_NUM_THREADS=2 $(BIN)/sphbench --config scenes/paper.toml --steps $(BENCH_STEPS) --set sph.av_switch=balsara; \
	  echo "== single"; OMP_NUM_THREADS=2 $(BIN)/sphbench --config scenes/paper.toml --steps $(BENCH_STEPS) --set sph.pair_precision=single; \
	  echo "== kernel"; OMP_NUM_THREADS=2 $(ROOT)/build/bench/pairkernel 66 3.75 5; \
	  for k in $$(seq $(BENCH_PAIRS)); do \
	    echo "== pair $$k baseline"; OMP_NUM_THREADS=2 $(BENCH_BASE_DIR)/bin/sphbench --quiet --config $(BENCH_BASE_DIR)/pipelines/scenes/paper.toml --steps $(BENCH_STEPS); \
	    echo "== pair $$k default"; OMP_NUM_THREADS=2 $(BIN)/sphbench --quiet --config scenes/paper.toml --steps $(BENCH_STEPS); \
	    echo "== pair $$k single"; OMP_NUM_THREADS=2 $(BIN)/sphbench --quiet --config scenes/paper.toml --steps $(BENCH_STEPS) --set sph.pair_precision=single; \
	  done; } > $@.part
	mv $@.part $@

$(BENCH_DIR)/step.md: $(BENCH_DIR)/step_raw.txt bench/compare.py
	$(PY) bench/compare.py --baseline $(BENCH_BASELINE) --baseline-note "$(BENCH_NOTE)" \
	  --baseline-passes "$(BENCH_PASSES)" $< > $@.part
	mv $@.part $@
