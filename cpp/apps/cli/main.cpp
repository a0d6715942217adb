// cgakin: the command-line tool.  `cgakin --help` lists the subcommands.
//
// Exit codes: 0 ok; 1 the result failed its own check; 2 bad input (the message on
// stderr names the file or option and what is wrong).
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "cli.hpp"

namespace {

const char* kUsage =
    "usage: cgakin <command> [options]      (no command: cgakin demo)\n"
    "\n"
    "commands (each takes --json for one JSON document instead of a table):\n"
    "  calibrate --board 9x6 --square 0.025 LEFT... RIGHT... -o stereo.yml\n"
    "            [--left-glob G --right-glob G] [--ros] [--max-rms PX] [--annotate DIR]\n"
    "  triangulate --calib stereo.yml [--calib-right R.yaml] LEFT RIGHT\n"
    "            [--board 9x6 --square 0.025 | --points uv.csv] [--max-spacing-error M] [--annotate DIR]\n"
    "  touch     --calib stereo.yml LEFT RIGHT [--corner K] [--arm params.yml] [--head-on]\n"
    "            [--mount-file cam_to_arm.yml | --mount X Y Z ROLL PITCH YAW] [--annotate DIR]\n"
    "  track     VIDEO|'GLOB' [--n 10] [--threshold 20] [--min-mass 2000] [--max-frames N] [--annotate DIR]\n"
    "  ik        --arm5 X Y Z [--direction DX DY DZ] [--plane NX NY NZ] [--arm params.yml]\n"
    "  fk        --urdf FILE [--tip LINK] [--base LINK] Q1 Q2 ...\n"
    "  grasp     --corners X1 Y1 Z1 .. X4 Y4 Z4 | --circle CX CY CZ NX NY NZ R [--q0 Q1..Q5] [--rho 0.02]\n"
    "  hand-eye  --robot robot.csv --camera camera.csv [--setup eye_in_hand|eye_to_hand] [--no-refine]\n"
    "  hand-eye  --urdf robot.urdf --tip tool0 --joints joints.csv --board 9x6 --square 0.025\n"
    "            [--eye-to-hand] [--intrinsics camera.yml] [-o pose.yml] [--annotate DIR] IMAGES...\n"
    "            (16 numbers per line: row-major 4x4 base_T_tool and camera_T_board of each view)\n"
    "  demo      [--data DIR]   the paper's pipeline on OpenCV's sample pairs\n"
    "\n"
    "exit codes: 0 ok, 1 the result failed its own check, 2 bad input\n";

int dispatch(const std::string& cmd, int argc, char** argv) {
  using namespace cli;
  if (cmd == "calibrate") return cmd_calibrate(argc, argv, 2);
  if (cmd == "triangulate") return cmd_triangulate(argc, argv, 2);
  if (cmd == "touch") return cmd_touch(argc, argv, 2);
  if (cmd == "track") return cmd_track(argc, argv, 2);
  if (cmd == "ik") return cmd_ik(argc, argv, 2);
  if (cmd == "fk") return cmd_fk(argc, argv, 2);
  if (cmd == "grasp") return cmd_grasp(argc, argv, 2);
  if (cmd == "hand-eye") return cmd_hand_eye(argc, argv, 2);
  if (cmd == "demo") return cmd_demo(argc, argv, 2);
  throw BadInput("unknown command '" + cmd + "' (see `cgakin --help`)");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "demo";
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::fputs(kUsage, stdout);
    return cli::kOk;
  }
  for (int i = 2; i < argc; ++i)
    if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help")) {
      std::fputs(kUsage, stdout);
      return cli::kOk;
    }
  try {
    return dispatch(cmd, argc, argv);
  } catch (const cli::BadInput& e) {
    std::fprintf(stderr, "cgakin %s: error: %s\n", cmd.c_str(), e.what());
    return cli::kBadInput;
  } catch (const std::invalid_argument& e) {  // the library's own check of its input
    std::fprintf(stderr, "cgakin %s: error: %s\n", cmd.c_str(), e.what());
    return cli::kBadInput;
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "cgakin %s: error: OpenCV: %s\n", cmd.c_str(), e.msg.c_str());
    return cli::kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cgakin %s: error: %s\n", cmd.c_str(), e.what());
    return cli::kFailed;
  }
}
