#pragma once
// The table of `heft` commands. Each takes its arguments after the command name and returns the
// process exit code; failures throw heft::Error, which main() prints.
#include <string>
#include <vector>

namespace heft::app {

struct Command {
    const char* name;
    const char* usage;    // the one declaration of the command's options (app/command_args.h)
    const char* summary;
    int (*run)(int argc, char** argv);  // argv[0] is the command name
    bool pipeline = true;  // takes the pipeline options (--set, --params, --seed, ...)
};

const std::vector<Command>& commands();

int runParams(int argc, char** argv);
int runStereoMatch(int argc, char** argv);
int runStereoEval(int argc, char** argv);
int runStereoThresholds(int argc, char** argv);
int runTrackThresholds(int argc, char** argv);
int runSimRecord(int argc, char** argv);
int runDemo(int argc, char** argv);
int runTrainArm(int argc, char** argv);
int runTeach(int argc, char** argv);
class Args;
}  // namespace heft::app
namespace heft::hw {
struct Settings;
}  // namespace heft::hw
namespace heft::app {

// The experiments that need PCL (app/experiment_rgbd.h), given by the executable that has them.
struct RgbdExperiments {
    int (*rgbd)(const Args& args, hw::Settings& settings);
    int (*radialShapes)(const Args& args, hw::Settings& settings);
};
int runExperiment(int argc, char** argv, const RgbdExperiments& rgbd);
int runGui(int argc, char** argv);
int runDb(int argc, char** argv);
int runLearnImage(int argc, char** argv);
int runRecognize(int argc, char** argv);
int runRecognizeEval(int argc, char** argv);
int runCompare(int argc, char** argv);
int runPaths(int argc, char** argv);
int runLabels(int argc, char** argv);
int runCalibrate(int argc, char** argv);
int runExtract(int argc, char** argv);
int runExtractEval(int argc, char** argv);
int runRecord(int argc, char** argv);
int runTrackEval(int argc, char** argv);
int runArm(int argc, char** argv);
int runRgbdTeach(int argc, char** argv);
int runRgbdRecognize(int argc, char** argv);
int runArmServer(int argc, char** argv);
int runSimServe(int argc, char** argv);
int runCalibrateHandEye(int argc, char** argv);

}  // namespace heft::app
