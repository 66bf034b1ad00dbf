# The two commands of the README, and the steps they are made of.
#   make main   installs what is needed, builds, and runs the main job (the thesis's worst case
#               in host emulation, with results and plots under out/main/)
#   make test   installs what is needed, builds host and target, and runs every test
.PHONY: main test setup configure rths host target clean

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
	./build/bin/rths run examples/tests/thesis-worst-case-5hz.json --out out/main

test: target
	ctest --preset host

clean:
	rm -rf build out
