# The two commands of the README, and the steps they are made of.
#   make main   installs what is needed, builds, and runs the main job (the thesis's worst case
#               in host emulation, with results and plots under out/main/)
#   make test   installs what is needed and runs every test once: the ones that need QEMU,
#               User-Mode Linux or an optimised build (label "plain": target images, CAN in UML,
#               benchmarks, the generated bad-input sweep) in the plain build, every other one
#               under AddressSanitizer + UndefinedBehaviorSanitizer, and the multi-threaded ones
#               again under ThreadSanitizer (tests/CMakeLists.txt says how a test is "plain")
.PHONY: main test setup host target plain-suite sanitizers asan-build asan tsan configure rths clean

JOBS ?= 2

setup:
	./host-tools/setup-debian.sh

configure: setup
	cmake --preset host

# The main job needs the rths binary alone, not the tests and benchmarks of `host`.
rths: configure
	cmake --build --preset host -j $(JOBS) --target rths

host: configure
	cmake --build --preset host -j $(JOBS)

target: host
	cmake --preset mps2-an386
	cmake --build --preset mps2-an386 -j $(JOBS)

main: rths
	./build/bin/rths run examples/tests/thesis-worst-case-5hz.json --out out/main --force

# What the "plain" tests need: rths, the benchmarks, the QEMU/UML programs, and the target images.
plain-suite: configure
	cmake --build --preset host -j $(JOBS) --target rths_plain_suite
	cmake --preset mps2-an386
	cmake --build --preset mps2-an386 -j $(JOBS)

# (`ctest --preset host` after `make target` runs every test in the plain build instead.)
test: plain-suite
	ctest --preset plain
	$(MAKE) asan-build
	tests/every_test_runs_once.sh build build/asan
	ctest --preset asan
	$(MAKE) tsan

# Any sanitizer report fails its test (-fno-sanitize-recover=all, halt_on_error=1).
sanitizers: asan tsan

asan-build: setup
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)

asan: asan-build
	ctest --preset asan

tsan: setup
	cmake --preset tsan
	cmake --build --preset tsan -j $(JOBS)
	ctest --preset tsan

clean:
	rm -rf build out
