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
