// grasp — the command-line tool: train, orient and evaluate the approach learner, simulate
// training data, record demonstrations on a robot, run the paper's experiments.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cli.h"

namespace {

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Command kCommands[] = {
    {"demo", cli::cmd_demo, "the main job: the paper's experiments in the simulator, with a report"},
    {"simulate", cli::cmd_simulate, "write a training dataset folder from the simulator"},
    {"record", cli::cmd_record, "teach on a robot: capture views, record demonstrated poses"},
    {"train", cli::cmd_train, "train a model on a dataset folder"},
    {"eval", cli::cmd_eval, "the paper's protocol on a labelled dataset (leave-one-out or a model)"},
    {"orient", cli::cmd_orient, "the approach for an object in a capture (and joints with an arm)"},
    {"segment", cli::cmd_segment, "preprocessing alone: table, removed points, the isolated object"},
    {"info", cli::cmd_info, "describe a model file"},
    {"plugin", cli::cmd_plugin, "plugin check FILE.so: conformance run of a driver"},
    {"bench", cli::cmd_bench, "the headline performance figures (train, load, orient, memory pass)"},
    {"version", cli::cmd_version, "library and ABI versions"},
};

void usage(FILE* out) {
  std::fprintf(out,
               "usage: grasp <command> [options]   (grasp <command> --help for its options)\n\n"
               "How a robot hand should approach an unknown object, learned from demonstrations\n"
               "(Balaguer & Carpin). Commands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out,
               "\nEvery command prints text for people, or one JSON document on stdout with --json\n"
               "(progress and logs go to stderr). Exit status: 0 success, 1 failure, 2 bad usage.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? cli::kExitUsage : cli::kExitOk;
  }
  if (!std::strcmp(argv[1], "--version")) return cli::cmd_version(argc, argv);
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) != 0) continue;
    try {
      return c.run(argc, argv);
    } catch (const cli::UsageError& e) {
      std::fprintf(stderr, "grasp %s: %s\n", c.name, e.what());
      return cli::kExitUsage;
    } catch (const cli::Failure& e) {
      std::fprintf(stderr, "grasp %s: %s\n", c.name, e.what());
      return cli::kExitFailure;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "grasp %s: %s\n", c.name, e.what());
      return cli::kExitFailure;
    }
  }
  std::fprintf(stderr, "grasp: unknown command \"%s\"\n\n", argv[1]);
  usage(stderr);
  return cli::kExitUsage;
}
