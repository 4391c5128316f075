#include "core/label/label_files.h"
#include "core/io/json_text.h"
#include "core/io/image_file.h"

#include "core/error.h"
#include "core/io/atomic_file.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>

namespace fs = std::filesystem;

namespace heft {

namespace {

// A file name from an image name: letters, digits, '-', '_' and '.' kept, the rest '_'.
std::string fileStem(const std::string& name) {
    std::string s = name;
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
    return s.empty() ? "image" : s;
}

}  // namespace

int exportLabels(const std::vector<db::TestImage>& images, const std::string& dir) {
    fs::create_directories(dir);
    std::set<std::string> used;
    int n = 0;
    for (const auto& img : images) {
        if (img.labels.empty()) continue;
        std::string stem = fileStem(img.name);
        for (int k = 2; used.count(stem); ++k) stem = fileStem(img.name) + "-" + std::to_string(k);
        used.insert(stem);
        fs::path png = fs::path(dir) / (stem + ".png"), js = fs::path(dir) / (stem + ".json");
        if (!cv::imwrite(png.string(), img.labels)) throw Error("cannot write " + png.string());
        nlohmann::json classes = nlohmann::json::object();
        for (const auto& [v, c] : img.classes) {
            nlohmann::json jc = {{"kind", c.kind}};
            if (c.kind == "object") jc["object"] = c.object;
            classes[std::to_string(v)] = jc;
        }
        nlohmann::json doc = {{"image", img.name}, {"mask", png.filename().string()}, {"width", img.labels.cols},
                              {"height", img.labels.rows}, {"labelled_by", img.labelledBy}, {"classes", classes}};
        writeFileAtomically(js.string(), jsonText(doc, 2) + "\n");
        ++n;
    }
    return n;
}

std::vector<LabelFile> readLabelFiles(const std::string& dir) {
    if (!fs::is_directory(dir)) throw Error(dir + " is not a folder");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<LabelFile> out;
    for (const auto& js : files) {
        try {
            std::ifstream in(js);
            nlohmann::json doc = nlohmann::json::parse(in);
            LabelFile f;
            f.image = doc.at("image").get<std::string>();
            f.labelledBy = doc.value("labelled_by", "");
            fs::path png = js.parent_path() / doc.value("mask", js.stem().string() + ".png");
            f.mask = readImageFile(png.string(), cv::IMREAD_UNCHANGED);
            if (f.mask.empty()) throw Error("its mask " + png.string() + " is missing or not an image");
            if (f.mask.type() != CV_8U) throw Error("its mask " + png.string() + " is not one 8-bit channel");
            int w = doc.at("width"), h = doc.at("height");
            if (f.mask.cols != w || f.mask.rows != h)
                throw Error("its mask is " + std::to_string(f.mask.cols) + "x" + std::to_string(f.mask.rows) +
                            ", the JSON says " + std::to_string(w) + "x" + std::to_string(h));
            for (const auto& [key, c] : doc.at("classes").items()) {
                db::LabelClass lc{c.at("kind").get<std::string>(), c.value("object", "")};
                if (lc.kind != "background" && lc.kind != "arm" && lc.kind != "object")
                    throw Error("class " + key + " has kind '" + lc.kind + "' (background, arm or object)");
                if (lc.kind == "object" && lc.object.empty()) throw Error("class " + key + " is an object without a name");
                f.classes[std::stoi(key)] = lc;
            }
            bool present[256] = {};
            for (int y = 0; y < f.mask.rows; ++y)
                for (int x = 0; x < f.mask.cols; ++x) present[f.mask.at<uint8_t>(y, x)] = true;
            for (int v = 0; v < 256; ++v)
                if (present[v] && !f.classes.count(v))
                    throw Error("its mask has pixels of class " + std::to_string(v) + ", which the JSON does not name");
            out.push_back(std::move(f));
        } catch (const Error& e) {
            throw Error(js.string() + ": " + e.what());
        } catch (const std::exception& e) {
            throw Error(js.string() + ": not a label file (" + e.what() + ")");
        }
    }
    if (out.empty()) throw Error(dir + " holds no label files (*.json with their PNG masks)");
    return out;
}

double labelAgreement(const cv::Mat& a, const cv::Mat& b, const std::vector<cv::Point2f>& points) {
    if (a.size() != b.size()) throw Error("the two label masks differ in size");
    if (points.empty()) return 1.0;
    int same = 0;
    for (auto p : points) {
        cv::Point q(std::clamp(int(std::lround(p.x)), 0, a.cols - 1), std::clamp(int(std::lround(p.y)), 0, a.rows - 1));
        same += a.at<uint8_t>(q) == b.at<uint8_t>(q);
    }
    return double(same) / double(points.size());
}

}  // namespace heft
