# dustsph: build, test, demo and the pipelines.
# `make` builds bin/*, `make test` runs unit and end-to-end tests,
# `make demo` runs a small collision from lattice to four-population table.

CXX      ?= g++
WERROR   := $(if $(CI),-Werror,)
VERSION  := $(shell git describe --always --dirty --tags 2>/dev/null || echo unknown)
DEPFLAGS  = -MMD -MP
# lib/ in folders by stage, from the bottom up (lib/*/README.md says what
# each may include); a file names its includes without the folder.
LIB_DIRS := core setup analysis io sph tool
CPPFLAGS += $(LIB_DIRS:%=-Ilib/%) $(patsubst -I%,-isystem %,$(shell pkg-config --cflags hdf5-serial eigen3 gsl 2>/dev/null)) \
            -DDUSTSPH_VERSION='"$(VERSION)"'
CXXFLAGS ?= -O3
ARCH     ?= -march=native
# The build folder: a second build with other flags lives beside the first,
# e.g. the generic x86-64 unit tests of .ci/run:
#   make BUILD=build/generic ARCH=-march=x86-64-v2 build/generic/unit_tests
# (bin/ holds the default build's tools; BINDIR moves them too).
BUILD    ?= build
BINDIR   ?= bin
CXXFLAGS += $(ARCH) -fno-math-errno
# GCC on x86 turns the pair loop's loads through 64-bit indices into hardware
# gathers, which are slower than its scalar loads on the processors measured
# (docs/performance-log.md, "64-bit neighbour indices"); the flag is passed
# only where the compiler has it.
NO_GATHER := $(shell $(CXX) -mtune-ctrl=^use_gather -x c++ -fsyntax-only /dev/null >/dev/null 2>&1 && echo '-mtune-ctrl=^use_gather')
CXXFLAGS += $(NO_GATHER)
CXXFLAGS += -std=c++17 -fopenmp -Wall -Wextra -Wpedantic -Wshadow $(WERROR)
LDLIBS   += $(shell pkg-config --libs hdf5-serial gsl 2>/dev/null) -fopenmp

LIB_SRC  := $(foreach d,$(LIB_DIRS),$(wildcard lib/$(d)/*.cpp))
LIB_OBJ  := $(LIB_SRC:lib/%.cpp=$(BUILD)/lib/%.o)
TOOL_SRC := $(wildcard tools/*.cpp)
TOOLS    := $(TOOL_SRC:tools/%.cpp=$(BINDIR)/%)
TEST_SRC := $(wildcard tests/unit/*.cpp)
TEST_OBJ := $(TEST_SRC:tests/unit/%.cpp=$(BUILD)/tests/%.o)
LIBA     := $(BUILD)/libdustsph.a

.PHONY: all deps test unit pytest bats demo clean validate bench paper accuracy initial stability  threshold dissipation energy energy-report ensemble ensemble-report convergence-report
all: $(TOOLS)

deps:
	@tools/install-deps.sh

$(BUILD)/lib/%.o: lib/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) $(DEPFLAGS) -c $< -o $@

$(BUILD)/tests/%.o: tests/unit/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) $(DEPFLAGS) -c $< -o $@

$(BUILD)/tools/%.o: tools/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) $(DEPFLAGS) -c $< -o $@

# The version is compiled into tool.o: rebuild it when `git describe` changes.
$(BUILD)/version.stamp: FORCE
	@mkdir -p $(@D)
	@echo '$(VERSION)' | cmp -s - $@ || echo '$(VERSION)' > $@
$(BUILD)/lib/tool/tool.o: $(BUILD)/version.stamp
.PHONY: FORCE
FORCE:

$(LIBA): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BINDIR)/%: $(BUILD)/tools/%.o $(LIBA)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $< $(LIBA) $(LDLIBS) -o $@

$(BUILD)/unit_tests: $(TEST_OBJ) $(LIBA)
	$(CXX) $(CXXFLAGS) $(TEST_OBJ) $(LIBA) $(LDLIBS) -lgtest -lgtest_main -pthread -o $@

unit: $(BUILD)/unit_tests
	OMP_NUM_THREADS=2 $(BUILD)/unit_tests

# The tests of the Python package python/dustsph (some run the tools).
pytest: $(TOOLS)
	/usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python

bats: $(TOOLS)
	bats tests/bats

# The README's test command: dependencies, build, unit tests, the Python
# package's tests, end-to-end tests.
test: deps
	@$(MAKE) --no-print-directory all $(BUILD)/unit_tests
	@UNIT_TESTS=$(BUILD)/unit_tests tests/run-all.sh

demo: deps
	@$(MAKE) --no-print-directory all
	pipelines/demo.sh

validate bench paper accuracy initial outcome threshold stability dissipation energy energy-report ensemble ensemble-report convergence-report: deps
	@$(MAKE) --no-print-directory all
	@$(MAKE) --no-print-directory -C pipelines $@

clean:
	rm -rf build bin $(BUILD) $(BINDIR)

-include $(LIB_OBJ:.o=.d) $(TEST_OBJ:.o=.d) $(TOOL_SRC:tools/%.cpp=$(BUILD)/tools/%.d)
# The tools' objects are kept after the link. Only they: with every target
# secondary, a header named in a dependency file that no longer exists (a
# header moved or removed) would not make its objects stale.
.SECONDARY: $(TOOL_SRC:tools/%.cpp=$(BUILD)/tools/%.o)
