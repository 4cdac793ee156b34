# engine: the run time a front end calls (face networks, face_infer, the
# gesture classifier and operations, edit history, the face model folder).
# engine/offline: what only the CLI's db/train/eval/gesture-train commands
# need (the database build, training data, training, evaluation). The run
# time never links the trainer: tests/layout checks it.
file(GLOB S2F_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(s2f_engine STATIC ${S2F_ENGINE_SOURCES})
target_include_directories(s2f_engine PUBLIC ${CMAKE_SOURCE_DIR})
# tinygltf (Debian libtinygltf-dev): the .glb writer and reader (mesh_glb.cpp).
find_package(TinyGLTF REQUIRED)
target_link_libraries(s2f_engine PUBLIC s2f_geom s2f_nn PRIVATE TinyGLTF::TinyGLTF)

file(GLOB S2F_OFFLINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/offline/*.cpp)
add_library(s2f_offline STATIC ${S2F_OFFLINE_SOURCES})
target_link_libraries(s2f_offline PUBLIC s2f_engine s2f_nn_train)
target_precompile_headers(s2f_offline PRIVATE <Eigen/Core> <Eigen/Dense> <vector> <string>)

# What each library links, for the layout check (tests/layout/check_layout.sh).
foreach(t s2f_base s2f_geom s2f_nn s2f_nn_train s2f_engine s2f_offline)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/layout/${t}.links
       CONTENT "$<TARGET_PROPERTY:${t},LINK_LIBRARIES>\n")
endforeach()

# Session-file fuzz target (libFuzzer needs clang): the JSON reader alone.
if(S2F_FUZZ)
  add_executable(fuzz_session_file ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_session_file.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/session_file_json.cpp ${CMAKE_CURRENT_SOURCE_DIR}/session_names.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/gesture_classes.cpp)
  target_include_directories(fuzz_session_file PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(fuzz_session_file PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_session_file PRIVATE -fsanitize=fuzzer,address,undefined)
  # s2f_base, not its sources: base/source_dirs.cpp's definitions are set in base/ only.
  target_link_libraries(fuzz_session_file PRIVATE s2f_base Eigen3::Eigen)
endif()
if(TARGET fuzz_session_file AND S2F_BUILD_TESTS AND S2F_FUZZ)
  # Bounded fuzzing in the sanitizer build's suite, seeded with the recorded
  # sessions and the malformed one (tests/data/).
  enable_testing()
  file(GLOB S2F_SESSION_SEED_FILES ${CMAKE_SOURCE_DIR}/tests/data/sessions/*.json)
  list(APPEND S2F_SESSION_SEED_FILES ${CMAKE_SOURCE_DIR}/tests/data/session_malformed.json)
  list(JOIN S2F_SESSION_SEED_FILES " " S2F_SESSION_SEEDS)
  add_test(NAME engine/fuzz_session_file COMMAND env "S2F_FUZZ_SEEDS=${S2F_SESSION_SEEDS}"
           sh ${CMAKE_SOURCE_DIR}/tests/fuzz/run_fuzz.sh fuzz_session_file 20 $<TARGET_FILE:fuzz_session_file>)
endif()
