# libFuzzer targets of every reader that takes outside bytes (clang, S2F_FUZZ=ON:
# the whole tree is then built with -fsanitize=fuzzer-no-link,address,undefined).
# The weights loader's target is nn/fuzz/fuzz_weights. Run: tests/fuzz/run_fuzz.sh.
set(S2F_FUZZ_TARGETS fuzz_png fuzz_obj fuzz_stroke_json fuzz_curve_log fuzz_model_files)
foreach(t ${S2F_FUZZ_TARGETS})
  add_executable(${t} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
  target_link_libraries(${t} PRIVATE s2f_offline)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_all DEPENDS ${S2F_FUZZ_TARGETS} fuzz_weights)
