// sketch2face: one binary, subcommands as in docs/system.md's command line contract.
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "ui/cli/args.h"

#include "ui/cli/commands.h"

namespace {

using s2f::cli::Command;

const Command kCommands[] = {
    {"db", "build the face database and bilinear model; sample meshes", s2f::cli::cmd_db},
    {"render", "draw the 256x256 sketch of a mesh (--augment, --no-wrinkles)", s2f::cli::cmd_render},
    {"demo", "headless demo: sample a face, write a mesh and a picture", s2f::cli::cmd_demo},
    {"bench", "speed figures (nn kernels and networks); --json", s2f::cli::cmd_bench},
    {"gesture", "classify a pen gesture; train / eval the gesture CNN", s2f::cli::cmd_gesture},
    {"train", "train a face regression network (three steps, resumable)", s2f::cli::cmd_train},
    {"eval", "mean vertex error (mm) of the face networks on the held-out models; --json", s2f::cli::cmd_eval},
    {"faces", "new ICT faces with their landmarks and outline, for independent drawings", s2f::cli::cmd_faces},
    {"infer", "sketch PNG (or labelled strokes) to a face mesh", s2f::cli::cmd_infer},
    {"session", "replay or check a sketching session file (docs/session_format.md)", s2f::cli::cmd_session},
    {"weights", "look into a weights file; make its int8 version (quantize)", s2f::cli::cmd_weights},
    {"ui", "the desktop app: canvas, 3D face, modes and tools (--kiosk, --replay)", s2f::cli::cmd_ui},
};

void print_usage() {
  std::printf("usage: sketch2face <command> [options]   (sketch2face <command> --help)\n\n");
  for (const Command& c : kCommands) std::printf("  %-10s %s\n", c.name, c.summary);
}

int run(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    print_usage();
    return argc < 2 ? 2 : 0;
  }
  for (const Command& c : kCommands)
    if (std::string(argv[1]) == c.name) return c.run(argc - 1, argv + 1);
  std::fprintf(stderr, "sketch2face: unknown command '%s' (see sketch2face --help)\n", argv[1]);
  return 2;
}

}  // namespace

// Nothing escapes: an exception becomes one line and exit code 70 (args.h).
int main(int argc, char** argv) {
  const std::string cmd = argc >= 2 ? argv[1] : "";
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    return s2f::cli::fail(cmd, "out of memory", s2f::cli::kExitInternal);
  } catch (const std::exception& e) {
    return s2f::cli::fail(cmd, std::string("internal error: ") + e.what(), s2f::cli::kExitInternal);
  } catch (...) {
    return s2f::cli::fail(cmd, "internal error (unknown exception)", s2f::cli::kExitInternal);
  }
}
