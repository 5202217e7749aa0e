# Verification against derived answers, run end to end through the aerofrac binary.
# Debian's python3 (scripts/install-deps --with-tests); the scripts need no NumPy.
if(EXISTS /usr/bin/python3)
  set(AF_VERIFY_PYTHON /usr/bin/python3)
else()
  set(AF_VERIFY_PYTHON python3)
endif()
# The compaction wave's speed against c = sqrt(P0 / (phi rho_s rho_m)) at three (P0, rho_m)
# pairs and two P_I (docs/model.md, section 8): four 1-thread runs of
# configs/verify/compaction_wave.toml and a frozen-grain control, 30-36 s in all in a release
# build. Left out of the sanitizer build, where the same runs take several minutes; the release
# suite runs it.
if(NOT AEROFRAC_SANITIZE)
  add_test(NAME verify.CompactionWaveSpeed
           COMMAND ${AF_VERIFY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compaction_wave_test.py
                   $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR})
  set_tests_properties(verify.CompactionWaveSpeed PROPERTIES TIMEOUT 300
                       ENVIRONMENT OMP_NUM_THREADS=1)
endif()
