#include "hw/sources/image_list_source.h"
#include "core/io/image_file.h"

#include "core/error.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace heft::hw {

ImageListSource::ImageListSource(std::string description, StereoCalibration calib, std::vector<ImagePair> pairs,
                                 double frameRate_hz)
    : description_(std::move(description)), calib_(std::move(calib)), pairs_(std::move(pairs)),
      frameRate_(frameRate_hz) {
    if (pairs_.empty()) throw Error(description_ + ": no stereo pairs found");
    if (!(frameRate_ > 0)) throw Error(description_ + ": the frame rate must be positive");
}

std::optional<StereoFrame> ImageListSource::next() {
    if (next_ >= pairs_.size()) return std::nullopt;
    const ImagePair& p = pairs_[next_];
    StereoFrame f;
    f.index = int64_t(next_++);
    f.time_s = p.time_s;
    cv::Mat left, right;
    try {
        left = readImageFile(p.left, cv::IMREAD_UNCHANGED);
        right = readImageFile(p.right, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
        throw Error(p.left + ": cannot be decoded (" + e.msg + ")");
    }
    if (left.empty()) throw Error(p.left + ": frame " + std::to_string(f.index) + " is missing or not a readable image");
    if (right.empty()) throw Error(p.right + ": frame " + std::to_string(f.index) + " is missing or not a readable image");
    if (left.depth() != CV_8U) left.convertTo(left, CV_8U, left.depth() == CV_16U ? 1.0 / 257 : 1.0);
    if (right.depth() != CV_8U) right.convertTo(right, CV_8U, right.depth() == CV_16U ? 1.0 / 257 : 1.0);
    if (left.size() != calib_.imageSize())
        throw Error(p.left + ": " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                    " pixels, the calibration says " + std::to_string(calib_.imageSize().width) + "x" +
                    std::to_string(calib_.imageSize().height));
    if (right.size() != left.size() || right.type() != left.type())
        throw Error(p.right + ": size or channels differ from the left image " + p.left);
    calib_.rectify(left, right, f.left, f.right);
    return f;
}

namespace {

// EuRoC data.csv: "#timestamp [ns],filename".
std::map<int64_t, std::string> readEurocCsv(const fs::path& camDir) {
    fs::path csv = camDir / "data.csv";
    std::ifstream in(csv);
    if (!in) throw Error(csv.string() + ": missing (not an EuRoC camera folder)");
    std::map<int64_t, std::string> out;
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        auto comma = line.find(',');
        try {
            if (comma == std::string::npos) throw std::invalid_argument("no comma");
            out[std::stoll(line.substr(0, comma))] = (camDir / "data" / line.substr(comma + 1)).string();
        } catch (const std::exception&) {
            throw Error(csv.string() + ":" + std::to_string(lineNo) + ": malformed row '" + line + "'");
        }
    }
    if (out.empty()) throw Error(csv.string() + ": lists no images");
    return out;
}

bool isImage(const fs::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), ::tolower);
    return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".pgm" || e == ".ppm" || e == ".bmp" || e == ".tif" ||
           e == ".tiff";
}

std::vector<std::string> sortedImages(const fs::path& dir, const std::string& prefix) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && isImage(e.path()) && e.path().filename().string().rfind(prefix, 0) == 0)
            out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

std::unique_ptr<ImageListSource> openEuroc(const std::string& dirIn) {
    fs::path dir(dirIn);
    if (!fs::is_directory(dir)) throw Error(dirIn + ": EuRoC folder not found");
    if (fs::is_directory(dir / "mav0")) dir /= "mav0";
    if (!fs::is_directory(dir / "cam0") || !fs::is_directory(dir / "cam1"))
        throw Error(dirIn + ": not an EuRoC/ASL folder (needs mav0/cam0 and mav0/cam1)");
    StereoCalibration calib = StereoCalibration::load((dir / "cam0" / "sensor.yaml").string());
    auto left = readEurocCsv(dir / "cam0"), right = readEurocCsv(dir / "cam1");
    std::vector<ImagePair> pairs;
    int64_t t0 = left.begin()->first;
    for (const auto& [t, file] : left) {
        auto r = right.find(t);
        if (r == right.end()) continue;  // cam1 has no frame at this instant
        pairs.push_back({double(t - t0) * 1e-9, file, r->second});
    }
    if (pairs.empty()) throw Error(dirIn + ": cam0 and cam1 share no timestamp");
    double rate = pairs.size() > 1 ? double(pairs.size() - 1) / (pairs.back().time_s - pairs.front().time_s) : 20.0;
    std::string what = "euroc " + dirIn + " (" + std::to_string(pairs.size()) + " pairs";
    if (pairs.size() < left.size()) what += ", " + std::to_string(left.size() - pairs.size()) + " left frames unpaired";
    return std::make_unique<ImageListSource>(what + ")", calib, std::move(pairs), rate);
}

std::unique_ptr<ImageListSource> openMiddlebury(const std::string& dirIn) {
    fs::path dir(dirIn);
    if (!fs::is_directory(dir)) throw Error(dirIn + ": Middlebury folder not found");
    if (!fs::exists(dir / "calib.txt")) throw Error(dirIn + ": not a Middlebury pair (calib.txt is missing)");
    StereoCalibration calib = StereoCalibration::load((dir / "calib.txt").string());
    std::vector<ImagePair> pairs{{0.0, (dir / "im0.png").string(), (dir / "im1.png").string()}};
    return std::make_unique<ImageListSource>("middlebury " + dirIn, calib, std::move(pairs), 1.0);
}

std::unique_ptr<ImageListSource> openImageFolder(const std::string& dirIn, const std::string& calibPath,
                                                 double frameRate_hz) {
    fs::path dir(dirIn);
    if (!fs::is_directory(dir)) throw Error(dirIn + ": image folder not found");
    std::vector<std::string> left, right;
    if (fs::is_directory(dir / "left") && fs::is_directory(dir / "right")) {
        left = sortedImages(dir / "left", ""), right = sortedImages(dir / "right", "");
    } else {
        left = sortedImages(dir, "left"), right = sortedImages(dir, "right");
    }
    if (left.empty()) throw Error(dirIn + ": no images (expected left/ and right/ folders, or left*/right* files)");
    if (left.size() != right.size())
        throw Error(dirIn + ": " + std::to_string(left.size()) + " left images but " + std::to_string(right.size()) +
                    " right images");
    std::string calibFile = calibPath.empty() ? (dir / "calib.yml").string() : calibPath;
    if (!fs::exists(calibFile))
        throw Error(dirIn + ": no calibration (put calib.yml in the folder or pass --calib FILE)");
    cv::Mat first = readImageFile(left.front(), cv::IMREAD_UNCHANGED);
    StereoCalibration calib = StereoCalibration::load(calibFile, first.size());
    std::vector<ImagePair> pairs;
    for (size_t i = 0; i < left.size(); ++i) pairs.push_back({double(i) / frameRate_hz, left[i], right[i]});
    return std::make_unique<ImageListSource>("folder " + dirIn, calib, std::move(pairs), frameRate_hz);
}

}  // namespace heft::hw
