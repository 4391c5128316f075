// heft calibrate: stereo calibration from chessboard pairs (an OpenCV image list or a folder).
#include "app/chessboard_args.h"
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/calib/stereo_calibrator.h"
#include "core/calibration.h"
#include "core/error.h"

#include <cstdio>
#include <filesystem>

namespace heft::app {

int runCalibrate(int argc, char** argv) {
    Args args = argsFor("calibrate", argc, argv);
    ChessboardSpec board = chessboardFromArgs(args);
    board.maxRms_px = args.getDouble("max-rms", board.maxRms_px, 0.01, 100, "px");
    std::string out = args.require("out");
    auto pairs = stereoImagePairs(args.require("images"));
    StereoCalibrationResult r = calibrateStereo(pairs, board);
    saveStereoCalibration(r, out);
    StereoCalibration check = StereoCalibration::load(out);  // what every other command will read
    if (args.has("ros")) {
        std::filesystem::create_directories(args.require("ros"));
        saveRosCameraInfo(r, 0, "left", (std::filesystem::path(args.require("ros")) / "left.yaml").string());
        saveRosCameraInfo(r, 1, "right", (std::filesystem::path(args.require("ros")) / "right.yaml").string());
    }
    auto cam = [](const CameraIntrinsics& c) {
        return nlohmann::json{{"fx", c.K.at<double>(0, 0)}, {"fy", c.K.at<double>(1, 1)}, {"cx", c.K.at<double>(0, 2)},
                              {"cy", c.K.at<double>(1, 2)}, {"distortion", std::vector<double>(c.D.begin<double>(), c.D.end<double>())},
                              {"rms", c.rms}};
    };
    nlohmann::json doc = {{"pairs", pairs.size()}, {"pairs_found", r.pairsFound}, {"pairs_used", r.pairsUsed},
                          {"rejected", r.rejected}, {"rms", r.rms}, {"per_view_rms", r.perViewError_px},
                          {"left", cam(r.left)}, {"right", cam(r.right)}, {"baseline", r.baseline_m()},
                          {"image_size", {r.imageSize.width, r.imageSize.height}},
                          {"rectified", {{"fx", check.fx()}, {"baseline_m", check.baseline_m()}}}, {"out", out}};
    if (args.has("json")) writeJson(doc, args.require("json"));
    std::printf("%d of %zu pairs found, stereo RMS %.3f px; left fx %.2f, right fx %.2f, baseline %.4f m -> %s\n",
                r.pairsFound, pairs.size(), r.rms, r.left.K.at<double>(0, 0), r.right.K.at<double>(0, 0), r.baseline_m(),
                out.c_str());
    return 0;
}

}  // namespace heft::app
