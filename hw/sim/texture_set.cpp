#include "hw/sim/texture_set.h"
#include "core/io/image_file.h"

#include "core/error.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;

namespace heft::hw::sim {

void TextureSet::add(const std::string& name, const cv::Mat& bgr) {
    std::vector<cv::Mat> pyr{bgr};
    while (std::min(pyr.back().cols, pyr.back().rows) > 8) {
        cv::Mat down;
        cv::pyrDown(pyr.back(), down);
        pyr.push_back(down);
    }
    levels_.push_back(std::move(pyr));
    names_.push_back(name);
}

TextureSet TextureSet::fromFolder(const std::string& dir) {
    if (!fs::is_directory(dir)) throw Error("texture folder " + dir + " does not exist");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".tif" || ext == ".tiff")
            files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    TextureSet set;
    set.origin_ = dir;
    for (const auto& f : files) {
        cv::Mat img = readImageFile(f.string(), cv::IMREAD_COLOR);
        if (img.empty() || std::min(img.cols, img.rows) < 32) continue;  // unreadable or too small
        set.add(f.filename().string(), img);
    }
    if (set.size() == 0) throw Error("texture folder " + dir + " has no readable images (jpg, png, bmp, tif)");
    return set;
}

TextureSet TextureSet::procedural(int count, unsigned seed) {
    TextureSet set;
    set.origin_ = "procedural";
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    const int n = 512;
    for (int k = 0; k < count; ++k) {
        cv::Mat img(n, n, CV_8UC3);
        cv::Scalar a(u(rng) * 255, u(rng) * 255, u(rng) * 255), b(u(rng) * 255, u(rng) * 255, u(rng) * 255);
        for (int y = 0; y < n; ++y) img.row(y).setTo(a * (1.0 - y / double(n)) + b * (y / double(n)));
        auto colour = [&] { return cv::Scalar(u(rng) * 255, u(rng) * 255, u(rng) * 255); };
        auto pt = [&] { return cv::Point(int(u(rng) * n), int(u(rng) * n)); };
        // Shapes at many scales give SIFT blobs and corners at every octave.
        for (int i = 0; i < 260; ++i) {
            double scale = std::pow(2.0, 1.0 + u(rng) * 5.0);  // 2 .. 64 px
            int kind = int(u(rng) * 4);  // no text: repeated glyphs along a row would be ambiguous for stereo
            if (kind == 0) cv::circle(img, pt(), int(scale), colour(), cv::FILLED, cv::LINE_AA);
            else if (kind == 1) {
                cv::RotatedRect r(pt(), cv::Size2f(float(scale * 2), float(scale * (0.4 + u(rng)))), float(u(rng) * 180));
                cv::ellipse(img, r, colour(), cv::FILLED, cv::LINE_AA);
            } else if (kind == 2) {
                cv::Point p = pt();
                cv::rectangle(img, p, p + cv::Point(int(scale * (0.5 + u(rng))), int(scale * (0.5 + u(rng)))), colour(),
                              cv::FILLED, cv::LINE_AA);
            } else if (kind == 3) {
                cv::line(img, pt(), pt(), colour(), 1 + int(u(rng) * 4), cv::LINE_AA);
            } else {
                std::string text;
                for (int c = 0; c < 1 + int(u(rng) * 5); ++c) text += char('A' + int(u(rng) * 26));
                cv::putText(img, text, pt(), cv::FONT_HERSHEY_SIMPLEX, scale / 24.0, colour(), 1 + int(scale / 16),
                            cv::LINE_AA);
            }
        }
        cv::GaussianBlur(img, img, cv::Size(3, 3), 0.7);
        set.add("procedural-" + std::to_string(k), img);
    }
    return set;
}

int TextureSet::addMaterial(const std::string& name, const cv::Scalar& bgr, double contrast, unsigned seed) {
    const int n = 1024;
    cv::Mat acc = cv::Mat::zeros(n, n, CV_32F);
    cv::RNG rng(seed);
    double amplitude = 1.0, total = 0;
    for (int cells = 4; cells <= n / 2; cells *= 2, amplitude *= 0.6) {
        cv::Mat coarse(cells, cells, CV_32F), up;
        rng.fill(coarse, cv::RNG::UNIFORM, -1.0, 1.0);
        cv::resize(coarse, up, cv::Size(n, n), 0, 0, cv::INTER_CUBIC);
        acc += up * amplitude;
        total += amplitude;
    }
    acc /= total;
    std::vector<cv::Mat> ch(3);
    for (int c = 0; c < 3; ++c) ch[c] = bgr[c] * (1.0 + contrast * acc);
    cv::Mat img;
    cv::merge(ch, img);
    img.convertTo(img, CV_8UC3);
    add(name, img);
    ++materials_;
    return size() - 1;
}

int TextureSet::addMaterialImage(const std::string& name, const cv::Mat& bgr) {
    add(name, bgr);
    ++materials_;
    return size() - 1;
}

int TextureSet::find(const std::string& name) const {
    for (int i = 0; i < size(); ++i)
        if (names_[i] == name) return i;
    return -1;
}

const cv::Mat& TextureSet::level(int image, int level) const {
    const auto& pyr = levels_.at(image);
    return pyr[std::clamp(level, 0, int(pyr.size()) - 1)];
}

TextureSlot TextureSet::pickFrom(int image, std::mt19937& rng, double aspect, double minF, double maxF) const {
    std::uniform_real_distribution<double> u(0, 1);
    const cv::Mat& img = levels_.at(image).front();
    double f = minF + (maxF - minF) * u(rng);
    double w = img.cols * f, h = w / aspect;
    if (h > img.rows * f) h = img.rows * f, w = h * aspect;
    TextureSlot s;
    s.image = image;
    s.region = cv::Rect2d(u(rng) * (img.cols - w), u(rng) * (img.rows - h), w, h);
    return s;
}

TextureSlot TextureSet::pick(std::mt19937& rng, double aspect, double minF, double maxF) const {
    int image = int(std::uniform_int_distribution<int>(0, std::max(1, photoCount()) - 1)(rng));
    return pickFrom(image, rng, aspect, minF, maxF);
}

}  // namespace heft::hw::sim
