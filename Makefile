# castaway — one-command entry points for a Debian 12 machine.
#   make demo    install what is missing, build, run the paper's scenario (outputs in out/)
#   make test    install what is missing, build, run the whole test suite (also under ASan/UBSan)
#   make bench   install what is missing, build, run the Google Benchmark programs
#   make deb     install what is missing, build, package it as build/castaway_<version>_<arch>.deb
#   make docs    install what is missing, write the API reference into build/docs/api/html/
BUILD    ?= build
JOBS     ?= $(shell nproc)
# castaway evaluate over MPI ranks (OpenMPI); `make MPI=OFF test` builds without it
MPI      ?= ON
# Unity builds (CMake compiles its sources in batches of 8) take about half the compile time of the
# Release and sanitizer builds; the ThreadSanitizer and fuzzing builds compile each source alone,
# so a source that misses an include still fails the suite. `make UNITY=OFF …` builds file by file.
UNITY    ?= ON
UNITY_FLAGS := -DCMAKE_UNITY_BUILD=$(UNITY) -DCMAKE_UNITY_BUILD_BATCH_SIZE=8
PACKAGES := cmake ninja-build g++ pkg-config libyaml-cpp-dev nlohmann-json3-dev libcli11-dev \
            libnlopt-dev libnlopt-cxx-dev libcairo2-dev libfftw3-dev fonts-dejavu-core libgtest-dev libgmock-dev \
            libbenchmark-dev libopenmpi-dev openmpi-bin clang libclang-rt-14-dev libcpp-httplib-dev libgeographiclib-dev libnetcdf-dev netcdf-bin \
            gdal-bin python3-gdal python3-netcdf4 python3-xarray python3-shapely pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-yaml python3-nbconvert python3-nbformat python3-ipykernel \
            dpkg-dev file doxygen chromium
SUDO     := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: deps console-deps configure build demo test unit-test sanitize tsan fuzz bench deb docs clean

deps:
	@missing=$$(for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	fi

# The search console's page: Node.js and npm (Debian's, unless a node is installed already), then the
# npm packages of console/package-lock.json, exactly (npm ci), when they are not there or older.
console-deps: deps
	@command -v npm >/dev/null 2>&1 || { echo "installing: nodejs npm"; \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends nodejs npm; }
	@if [ ! -f console/node_modules/.package-lock.json ] || \
	    [ console/package-lock.json -nt console/node_modules/.package-lock.json ]; then \
	  cd console && npm ci --no-audit --no-fund --loglevel=error; fi

configure: deps console-deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DCASTAWAY_WITH_MPI=$(MPI) -DCASTAWAY_BUILD_BENCHMARKS=ON \
	  $(UNITY_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/castaway run --force --out out/paper-static-greedy

# One Debian package of what `cmake --install` puts under /usr (cmake/package.cmake): install it
# with `apt-get install ./build/castaway_*.deb`.
deb: build
	cd $(BUILD) && cpack -G DEB

# The reference of the public headers (Doxygen, docs/Doxyfile.in; it compiles nothing), with the page
# that maps the paper's equations to the code, in $(BUILD)/docs/api/html/index.html, and the Python
# module's (pydoc, which needs the module built) in $(BUILD)/docs/api/html/python/castaway.html.
docs: configure
	cmake --build $(BUILD) -j $(JOBS) --target docs docs_python

# The whole suite: the Release build, again under AddressSanitizer and UndefinedBehaviorSanitizer,
# and a bounded libFuzzer run of the scenario parser.
test: unit-test sanitize tsan fuzz

unit-test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

SANITIZE_BUILD ?= build-sanitize
sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCASTAWAY_WITH_MPI=OFF \
	  -DCASTAWAY_BUILD_BENCHMARKS=OFF $(UNITY_FLAGS) \
	  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS)

# Two missions sharing one motion model and one detection table, on two threads, under
# ThreadSanitizer (the core library and its test program only).
TSAN_BUILD ?= build-tsan
tsan: deps
	cmake -S . -B $(TSAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCASTAWAY_WITH_MPI=OFF \
	  -DCMAKE_CXX_FLAGS="-fsanitize=thread"
	cmake --build $(TSAN_BUILD) -j $(JOBS) --target castaway_core_tests
	TSAN_OPTIONS=halt_on_error=1 $(TSAN_BUILD)/tests/castaway_core_tests

bench: build
	$(BUILD)/bench/castaway_bench
	$(BUILD)/bench/castaway_outputs_bench
	$(BUILD)/bench/castaway_windows_bench
	$(BUILD)/bench/castaway_filter_bench

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(TSAN_BUILD) $(FUZZ_BUILD) out

# libFuzzer on the scenario parser for FUZZ_SECONDS, seeded with the example scenarios; a crash
# fails the target and leaves its input in $(FUZZ_BUILD)/crash-* (make it a regression test).
# Then libFuzzer on the command line and its output folders for FUZZ_CLI_SECONDS, in a sandbox of
# its own under /tmp, seeded with tests/fuzz-cli/ and guided by its dictionary.
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_CLI_SECONDS ?= 30
fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCASTAWAY_BUILD_FUZZERS=ON -DCASTAWAY_BUILD_TESTS=OFF -DCASTAWAY_BUILD_BENCHMARKS=OFF -DCASTAWAY_WITH_MPI=OFF \
	  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_scenario fuzz_cli
	mkdir -p $(FUZZ_BUILD)/corpus $(FUZZ_BUILD)/corpus-cli
	cp examples/*.yaml tests/fuzz-regressions/* $(FUZZ_BUILD)/corpus/
	cp tests/fuzz-cli/*.args $(FUZZ_BUILD)/corpus-cli/
	cd $(FUZZ_BUILD) && ASAN_OPTIONS=detect_leaks=0 ./fuzz_scenario -max_total_time=$(FUZZ_SECONDS) -max_len=4096 \
	  -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 corpus
	# The target works in its sandbox: every path it is given is absolute.
	ASAN_OPTIONS=detect_leaks=0 $(FUZZ_BUILD)/fuzz_cli -max_total_time=$(FUZZ_CLI_SECONDS) -max_len=512 \
	  -timeout=30 -rss_limit_mb=2048 -close_fd_mask=3 -print_final_stats=1 -dict=$(CURDIR)/tests/fuzz-cli/cli.dict \
	  -artifact_prefix=$(CURDIR)/$(FUZZ_BUILD)/ $(CURDIR)/$(FUZZ_BUILD)/corpus-cli
