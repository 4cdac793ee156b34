# One Catch2 executable per library: tests/<dir>/**/<concept>.cpp mirror <dir>/.
find_package(Catch2 REQUIRED)
include(Catch)

add_library(s2f_test_main STATIC catch_main.cpp test_util.cpp)
target_link_libraries(s2f_test_main PUBLIC Catch2::Catch2 s2f_geom)
target_include_directories(s2f_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

function(s2f_add_test_dir dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(S2F_EXCLUDE_SOURCES)
    list(FILTER srcs EXCLUDE REGEX "${S2F_EXCLUDE_SOURCES}")
  endif()
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${dir} ${srcs})
  target_link_libraries(test_${dir} PRIVATE s2f_test_main ${ARGN})
  target_include_directories(test_${dir} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_precompile_headers(test_${dir} PRIVATE <catch2/catch.hpp> <Eigen/Core> <Eigen/Dense> <vector> <string>)
  # --warn NoTests: a name CTest cut (a ';' in it) matches nothing and fails, not passes.
  catch_discover_tests(test_${dir} TEST_PREFIX "${dir}/" EXTRA_ARGS --warn NoTests)
endfunction()

s2f_add_test_dir(base s2f_base)
s2f_add_test_dir(geom s2f_geom)
s2f_add_test_dir(nn s2f_nn s2f_nn_train)
s2f_add_test_dir(engine s2f_offline)

# The desktop app (ui/desktop): its logic with a mock renderer and no display
# (test_ui), and the window tests: each recording replayed in a real window
# under Xvfb with Mesa's software OpenGL, then its screenshot, layout file and
# saved session checked (tests/ui/desktop/window).
if(S2F_GUI)
  file(GLOB ui_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ui/desktop/*.cpp)
  add_executable(test_ui ${ui_srcs})
  target_link_libraries(test_ui PRIVATE s2f_test_main s2f_desktop_core)
  target_include_directories(test_ui PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(test_ui TEST_PREFIX "ui/" EXTRA_ARGS --warn NoTests)
  add_executable(check_window ui/desktop/window/check_window.cpp)
  target_link_libraries(check_window PRIVATE s2f_engine nlohmann_json::nlohmann_json)
  target_include_directories(check_window PRIVATE ${CMAKE_SOURCE_DIR})
  # app_*: recordings of the real window driven through the X server (scripts/record_app_sessions.py);
  # their saved session must also carry the committed tests/data/sessions/app_*.json's checksum.
  # pen_pressure: pointer events with a pen's pressure (Xvfb has no tablet): the saved strokes hold it,
  # the ink is thicker where it is high, and the app's XInput 2 reader started and found no pressure device.
  # reference: a picture to trace (--reference) shows through the paper where it was moved, and draws no stroke.
  foreach(name initial follow_up refine undo_export kiosk pen_pressure reference app_initial app_follow_up app_refine app_mixed)
    add_test(NAME ui/window_${name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ui/desktop/window/run_window_test.sh ${name} $<TARGET_FILE:sketch2face>
              $<TARGET_FILE:check_window> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/ui_window/${name})
    set_tests_properties(ui/window_${name} PROPERTIES TIMEOUT 900)
  endforeach()
  # The recovery offer: a drawing run killed (SIGKILL), the next start recovers
  # the autosave (or declines it) through recorded keys (window/run_recover_test.sh).
  add_test(NAME ui/window_recover
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ui/desktop/window/run_recover_test.sh $<TARGET_FILE:sketch2face>
            $<TARGET_FILE:check_window> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/ui_window/recover)
  set_tests_properties(ui/window_recover PROPERTIES TIMEOUT 900)
  # No model folder: the window says why (a layout file with the error, a screenshot), exit 1, no crash.
  add_test(NAME ui/window_missing_model
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ui/desktop/window/run_missing_model.sh $<TARGET_FILE:sketch2face>
            ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/ui_window/missing_model)
  set_tests_properties(ui/window_missing_model PROPERTIES TIMEOUT 300)
endif()

# The layout rules (docs/system.md, "Layout"): who may include and link whom.
add_test(NAME layout/rules
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/layout)

# The CLI's infer on a hand-drawn sketch (docs/freehand), and its refusals.
add_test(NAME cli/infer_freehand
  COMMAND sketch2face infer ${CMAKE_SOURCE_DIR}/docs/freehand/smile.png -o ${CMAKE_BINARY_DIR}/test_infer_smile.obj --json)
add_test(NAME cli/infer_refuses_wrong_size
  COMMAND sketch2face infer ${CMAKE_SOURCE_DIR}/docs/curve_handles.png -o ${CMAKE_BINARY_DIR}/test_infer_bad.obj)
set_tests_properties(cli/infer_refuses_wrong_size PROPERTIES PASS_REGULAR_EXPRESSION "sketch must be 256 x 256")
add_test(NAME cli/train_refuses_bad_epochs COMMAND sketch2face train --epochs 1,x,3 --out ${CMAKE_BINARY_DIR}/x.s2fw)
set_tests_properties(cli/train_refuses_bad_epochs PROPERTIES PASS_REGULAR_EXPRESSION "--epochs")

# Sessions (docs/session_format.md): the recorded ones replay to their checksum
# headlessly; infer writes a session's face as glTF binary; a malformed file is bad input.
# app_*: drawn in the real window (scripts/record_app_sessions.py, docs/session_format.md).
foreach(mode initial follow_up refine app_initial app_follow_up app_refine app_mixed app_gestures)
  add_test(NAME cli/session_check_${mode}
    COMMAND sketch2face session check ${CMAKE_SOURCE_DIR}/tests/data/sessions/${mode}.json --json)
  set_tests_properties(cli/session_check_${mode} PROPERTIES PASS_REGULAR_EXPRESSION "\"checksum\":\"ok\"")
endforeach()
# session restamp: a copy with its checksum altered is re-stamped and checks ok again, byte for byte
# the file it was; a malformed file is refused and left as it was.
add_test(NAME cli/session_restamp
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_session_restamp.sh $<TARGET_FILE:sketch2face> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/session_restamp)
add_test(NAME cli/infer_session_glb
  COMMAND sketch2face infer ${CMAKE_SOURCE_DIR}/tests/data/sessions/follow_up.json -o ${CMAKE_BINARY_DIR}/test_session_face.glb --json)
set_tests_properties(cli/infer_session_glb PROPERTIES PASS_REGULAR_EXPRESSION "\"mesh_hash\"")
add_test(NAME cli/session_refuses_malformed
  COMMAND sketch2face session check ${CMAKE_SOURCE_DIR}/tests/data/session_malformed.json)
set_tests_properties(cli/session_refuses_malformed PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli/infer_scan_json
  COMMAND sketch2face infer ${CMAKE_SOURCE_DIR}/docs/freehand/smile.png --scan -o ${CMAKE_BINARY_DIR}/test_infer_scan.glb --json)
set_tests_properties(cli/infer_scan_json PROPERTIES PASS_REGULAR_EXPRESSION "\"labels_found\":\\[\"silhouette\"")
add_test(NAME cli/infer_fit_json
  COMMAND sketch2face infer ${CMAKE_SOURCE_DIR}/docs/freehand/smile.png --fit -o ${CMAKE_BINARY_DIR}/test_infer_fit.obj --json)
set_tests_properties(cli/infer_fit_json PROPERTIES PASS_REGULAR_EXPRESSION "\"fit\":{\"points\":[1-9][0-9]*,\"on_ink\":[1-9]")
# --json output stays JSON when a path holds a quote, a backslash or a byte that is not UTF-8.
add_test(NAME cli/json_paths
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_json_paths.sh $<TARGET_FILE:sketch2face> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/json_paths)
set_tests_properties(cli/json_paths PROPERTIES TIMEOUT 900)

# The face drawings made outside the project (docs/independent_faces.md): the
# independent set and the held-out one, each read whole,
# figures finite, infer nearer than the mean face, each style within its guard.
add_test(NAME cli/eval_drawings
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_eval_drawings.py $<TARGET_FILE:sketch2face>)
set_tests_properties(cli/eval_drawings PROPERTIES TIMEOUT 900)
add_test(NAME cli/eval_drawings_heldout
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_eval_drawings.py $<TARGET_FILE:sketch2face> heldout)
set_tests_properties(cli/eval_drawings_heldout PROPERTIES TIMEOUT 900)

# Every bad input of docs/reliability.md: exit code, message, no hang, no
# sanitizer report (tests/cli/bad_inputs.tsv, data in tests/cli/data).
add_test(NAME cli/bad_inputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_bad_inputs.sh $<TARGET_FILE:sketch2face> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli/bad_inputs PROPERTIES TIMEOUT 900)

# Bounded fuzzing of every reader (tests/fuzz; the weights loader's is
# nn/fuzz_weights, the session file's engine/fuzz_session_file): 10 s each from
# the committed corpus, in the sanitizer build (S2F_FUZZ=ON, clang), which
# scripts/test_sanitized.sh makes and the test command runs.
if(S2F_FUZZ)
  foreach(t fuzz_png fuzz_obj fuzz_stroke_json fuzz_curve_log fuzz_model_files)
    add_test(NAME fuzz/${t} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${t} 10 $<TARGET_FILE:${t}>)
  endforeach()
endif()
