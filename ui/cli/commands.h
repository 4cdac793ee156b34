// The sketch2face subcommands: one file each (cmd_<name>.cpp), one table in main.cpp.
// Each run function gets argv from the subcommand name on (argv[0] == name),
// prints its own --help, returns 0 on success, non-zero with a one-line
// reason on stderr otherwise.
#pragma once

namespace s2f::cli {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);
};

int cmd_db(int argc, char** argv);
int cmd_demo(int argc, char** argv);
int cmd_render(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_gesture(int argc, char** argv);
int cmd_train(int argc, char** argv);
int cmd_eval(int argc, char** argv);
int cmd_eval_drawings(int argc, char** argv);  // eval --drawings
int cmd_eval_probes(int argc, char** argv);    // eval --probes
int cmd_faces(int argc, char** argv);
int cmd_infer(int argc, char** argv);
int cmd_session(int argc, char** argv);
int cmd_ui(int argc, char** argv);
int cmd_weights(int argc, char** argv);

}  // namespace s2f::cli
