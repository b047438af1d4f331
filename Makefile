# vantage — top-level entry points. `make demo` and `make test` install what is missing,
# configure a Release build in build/ and do their job.
BUILD    ?= build
ASAN_DIR ?= build-asan
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
JOBS     ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build test asan format-check format fuzz demo paper bench bench-python clean

all: build

deps:
	@./scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DVANTAGE_WERROR=ON $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j$(JOBS)

test: build
	@./scripts/install-deps.sh qgis || echo "QGIS could not be installed: the QGIS provider test (QgisProvider) will skip"
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

asan: deps
	cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVANTAGE_SANITIZE=ON -DVANTAGE_WERROR=ON
	cmake --build $(ASAN_DIR) -j$(JOBS)
	cd $(ASAN_DIR) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
		ctest --output-on-failure -j$(JOBS)

# The style of .clang-format over the library, the programs and the bindings (.ci/run checks it;
# `make format` applies it).
FORMAT_FILES = git ls-files 'src/*.cpp' 'src/*.hpp' 'include/*.hpp' 'apps/*.cpp' 'apps/*.hpp' 'python/src/*.cpp' 'python/src/*.hpp'
format-check: deps
	$(FORMAT_FILES) | xargs clang-format --dry-run --Werror

format: deps
	$(FORMAT_FILES) | xargs clang-format -i

# libFuzzer targets for every reader, each run FUZZ_SECONDS (CI: FUZZ_SECONDS=30) from the seed
# corpora in tests/fuzz/seeds; findings land in $(FUZZ_DIR)/findings/<target>/.
fuzz:
	@./scripts/install-deps.sh fuzz
	cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
		-DVANTAGE_FUZZ=ON -DVANTAGE_BUILD_TESTS=OFF
	cmake --build $(FUZZ_DIR) -j$(JOBS)
	./scripts/fuzz.sh $(FUZZ_DIR) $(FUZZ_SECONDS)

demo: build
	./scripts/demo.sh $(BUILD)/vantage

paper: build
	./scripts/paper.sh $(BUILD)/vantage reports/paper

bench: build
	$(BUILD)/vantage bench

# Two audits in two Python threads against one alone: the GIL released during the trace (docs/python.md).
bench-python: build
	PYTHONPATH=$(BUILD)/python /usr/bin/python3 tests/python/bench_threads.py

clean:
	rm -rf $(BUILD) $(ASAN_DIR) $(FUZZ_DIR)
