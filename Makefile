# The two commands of the README, and the steps they are made of.
#   make main   installs what is needed, builds, and runs the main job (the thesis's worst case
#               in host emulation, with results and plots under out/main/)
#   make test   installs what is needed, builds host and target, runs every test, then every
#               test that needs neither QEMU nor User-Mode Linux again under AddressSanitizer +
#               UndefinedBehaviorSanitizer, and the multi-threaded ones under ThreadSanitizer
.PHONY: main test setup host target sanitizers asan tsan configure rths clean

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

test: target
	ctest --preset host
	$(MAKE) sanitizers

# Any sanitizer report fails its test (-fno-sanitize-recover=all, halt_on_error=1).
sanitizers: asan tsan

asan: setup
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan

tsan: setup
	cmake --preset tsan
	cmake --build --preset tsan -j $(JOBS)
	ctest --preset tsan

clean:
	rm -rf build out
