# Unit tests of the skeleton's parts: core, coefficient image, signal blocks, converters, the
# simulated actuator, and the host tools' configuration readers.
rths_gtest_group(rths_unit_tests LABEL unit
                 DEFINITIONS RTHS_GROUND_MOTION_DIR="${PROJECT_SOURCE_DIR}/../shared/data/ground-motions")
