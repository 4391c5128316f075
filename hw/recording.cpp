#include "hw/recording.h"
#include "core/io/image_file.h"

#include "core/error.h"
#include "core/io/yaml_file.h"

#include <opencv2/core/eigen.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace heft::hw {

std::string frameFileName(int64_t index) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%06lld.png", static_cast<long long>(index));
    return buf;
}

RecordingWriter::RecordingWriter(const std::string& dir, const StereoCalibration& calib, const RecordingMeta& meta,
                                 const std::vector<Surface>* surfaces)
    : dir_(dir) {
    if (fs::exists(fs::path(dir) / "frames.csv"))
        throw Error(dir + ": already holds a recording; choose another --out folder");
    std::error_code ec;
    for (const char* sub : {"left", "right"}) fs::create_directories(fs::path(dir) / sub, ec);
    if (surfaces) {
        fs::create_directories(fs::path(dir) / "gt" / "labels", ec);
        fs::create_directories(fs::path(dir) / "gt" / "depth", ec);
    }
    if (ec) throw Error(dir + ": cannot create the recording folder (" + ec.message() + ")");
    calib.rectifiedGeometry().save((fs::path(dir) / "calib.yml").string());
    cv::FileStorage m((fs::path(dir) / "meta.yml").string(), cv::FileStorage::WRITE);
    cv::Mat R, t;
    cv::eigen2cv(meta.R_cw, R);
    cv::eigen2cv(meta.t_cw, t);
    m << "description" << meta.description << "frame_rate_hz" << meta.frameRate_hz << "R_cw" << R << "t_cw" << t;
    if (meta.armSpeed_mps > 0) m << "arm_speed_mps" << meta.armSpeed_mps;
    if (meta.cameraArmOffset_s) m << "camera_arm_offset_s" << *meta.cameraArmOffset_s;
    if (meta.workspace) {
        cv::Mat lo, hi;
        cv::eigen2cv(Eigen::Vector3d(meta.workspace->min()), lo);
        cv::eigen2cv(Eigen::Vector3d(meta.workspace->max()), hi);
        m << "workspace_min_m" << lo << "workspace_max_m" << hi;
    }
    m.release();
    if (surfaces) {
        std::ofstream s(fs::path(dir) / "gt" / "surfaces.csv");
        s << "id,class,name\n";
        for (const auto& sf : *surfaces) s << sf.id << ',' << surfaceClassName(sf.cls) << ',' << sf.name << '\n';
    }
    csv_.open(fs::path(dir) / "frames.csv");
    if (!csv_) throw Error(dir + "/frames.csv: cannot be written");
    csv_ << "index,time_s,arm_x,arm_y,arm_z,arm_qw,arm_qx,arm_qy,arm_qz,arm_moving\n";
}

void RecordingWriter::write(const StereoFrame& f, const GroundTruth* truth) {
    std::string name = frameFileName(f.index);
    fs::path d(dir_);
    if (!cv::imwrite((d / "left" / name).string(), f.left) || !cv::imwrite((d / "right" / name).string(), f.right))
        throw Error(dir_ + ": cannot write the images of frame " + std::to_string(f.index));
    if (truth && !truth->empty())
        truth->save((d / "gt" / "labels" / name).string(), (d / "gt" / "depth" / name).string());
    char buf[256];
    if (f.arm) {
        const auto& a = *f.arm;
        // Full precision: a replayed session must see exactly the poses the live one saw.
        std::snprintf(buf, sizeof buf, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n",
                      static_cast<long long>(f.index), f.time_s, a.position_m.x(), a.position_m.y(), a.position_m.z(),
                      a.orientation.w(), a.orientation.x(), a.orientation.y(), a.orientation.z(), a.moving ? 1 : 0);
    } else {
        std::snprintf(buf, sizeof buf, "%lld,%.17g,,,,,,,,\n", static_cast<long long>(f.index), f.time_s);
    }
    csv_ << buf;
    csv_.flush();
    ++count_;
}

namespace {

// A whole cell as a finite number: "2abc", "nan" and "inf" are refused with the place named.
double number(const std::string& cell, const std::string& where) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(cell, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != cell.size() || !std::isfinite(v)) throw Error(where + ": '" + cell + "' is not a finite number");
    return v;
}

double metaNumber(const cv::FileNode& n, const std::string& where) {
    if (!n.isReal() && !n.isInt()) throw Error(where + " is not a number");
    double v = double(n);
    if (!std::isfinite(v)) throw Error(where + " is not finite");
    return v;
}

cv::Mat metaMatrix(const cv::FileNode& n, const std::string& where) {
    cv::Mat m;
    if (n.isSeq()) {  // a plain list [x, y, z]
        std::vector<double> v;
        for (const auto& e : n) v.push_back(metaNumber(e, where));
        m = cv::Mat(v, true);
    } else {
        try {
            n >> m;
        } catch (const std::exception&) {  // cv::Exception, or std::length_error for a bad "dt"
            throw Error(where + " is not a matrix");
        }
    }
    m.convertTo(m, CV_64F);
    if (!cv::checkRange(m)) throw Error(where + " holds values that are not finite");
    return m;
}

void readMetaValues(const cv::FileStorage& m, const std::string& path, RecordingMeta& meta) {
    if (!m["description"].empty()) {
        if (!m["description"].isString()) throw Error(path + ": description is not text");
        m["description"] >> meta.description;
    }
    if (!m["frame_rate_hz"].empty()) {
        meta.frameRate_hz = metaNumber(m["frame_rate_hz"], path + ": frame_rate_hz");
        if (meta.frameRate_hz < 0.1 || meta.frameRate_hz > 1000)
            throw Error(path + ": frame_rate_hz " + std::to_string(meta.frameRate_hz) + " is outside 0.1 to 1000 Hz");
    }
    if (!m["R_cw"].empty()) {
        cv::Mat R = metaMatrix(m["R_cw"], path + ": R_cw");
        if (R.total() != 9) throw Error(path + ": R_cw must be 3x3");
        R = R.reshape(1, 3);
        if (cv::norm(R.t() * R, cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF) > 1e-3 || cv::determinant(R) < 0)
            throw Error(path + ": R_cw is not a rotation");
        cv::cv2eigen(R, meta.R_cw);
    }
    if (!m["t_cw"].empty()) {
        cv::Mat t = metaMatrix(m["t_cw"], path + ": t_cw");
        if (t.total() != 3) throw Error(path + ": t_cw must have 3 values");
        cv::cv2eigen(t.reshape(1, 3), meta.t_cw);
    }
    if (!m["arm_speed_mps"].empty()) {
        meta.armSpeed_mps = metaNumber(m["arm_speed_mps"], path + ": arm_speed_mps");
        if (meta.armSpeed_mps < 0 || meta.armSpeed_mps > 10) throw Error(path + ": arm_speed_mps must be 0 to 10 m/s");
    }
    if (!m["camera_arm_offset_s"].empty()) {
        meta.cameraArmOffset_s = metaNumber(m["camera_arm_offset_s"], path + ": camera_arm_offset_s");
        if (std::abs(*meta.cameraArmOffset_s) > 10) throw Error(path + ": camera_arm_offset_s must be within 10 s");
    }
    if (!m["workspace_min_m"].empty() || !m["workspace_max_m"].empty()) {
        cv::Mat lo = metaMatrix(m["workspace_min_m"], path + ": workspace_min_m");
        cv::Mat hi = metaMatrix(m["workspace_max_m"], path + ": workspace_max_m");
        if (lo.total() != 3 || hi.total() != 3) throw Error(path + ": workspace_min_m and workspace_max_m need 3 values each");
        Eigen::Vector3d a, b;
        cv::cv2eigen(lo.reshape(1, 3), a);
        cv::cv2eigen(hi.reshape(1, 3), b);
        if (!(a.array() < b.array()).all()) throw Error(path + ": workspace_min_m must be below workspace_max_m");
        meta.workspace = Eigen::AlignedBox3d(a, b);
    }
}

void readMeta(const std::string& path, RecordingMeta& meta) {
    cv::FileStorage m = openYamlFile(path, "meta.yml");
    if (!m.root().isMap()) throw Error(path + ": not a map of name: value lines");
    try {
        readMetaValues(m, path, meta);
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {  // OpenCV asserts on nodes of the wrong kind
        throw Error(path + ": a value has the wrong form (" + std::string(e.what()).substr(0, 120) + ")");
    }
}

}  // namespace

RecordingSource::RecordingSource(const std::string& dir) : dir_(dir) {
    fs::path d(dir);
    if (!fs::is_directory(d)) throw Error(dir + ": recording folder not found");
    if (!fs::exists(d / "frames.csv")) throw Error(dir + ": not a recording (frames.csv is missing)");
    if (!fs::exists(d / "calib.yml")) throw Error(dir + ": not a recording (calib.yml is missing)");
    calib_ = StereoCalibration::load((d / "calib.yml").string());
    if (fs::exists(d / "meta.yml")) readMeta((d / "meta.yml").string(), meta_);
    const std::string csvPath = (d / "frames.csv").string();
    std::ifstream csv(csvPath);
    std::string line;
    std::getline(csv, line);  // header
    int lineNo = 1;
    while (std::getline(csv, line)) {
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const std::string where = csvPath + ":" + std::to_string(lineNo);
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) cells.push_back(cell);
        if (cells.size() < 2) throw Error(where + ": a row is frame,time_s[,arm x,y,z,qw,qx,qy,qz,moving], not '" + line + "'");
        Row r;
        double index = number(cells[0], where + " frame");
        if (index < 0 || index != std::floor(index) || index > 1e12) throw Error(where + ": frame '" + cells[0] + "' is not a frame number");
        r.index = int64_t(index);
        r.time = number(cells[1], where + " time_s");
        if (!rows_.empty() && !(r.time > rows_.back().time))
            throw Error(where + ": time_s " + cells[1] + " does not increase (the previous frame is at " +
                        std::to_string(rows_.back().time) + " s)");
        if (!rows_.empty() && r.index <= rows_.back().index) throw Error(where + ": frame numbers must increase");
        if (cells.size() >= 10 && !cells[2].empty()) {
            ArmState a;
            a.time_s = r.time;
            a.position_m = {number(cells[2], where + " arm x"), number(cells[3], where + " arm y"), number(cells[4], where + " arm z")};
            Eigen::Quaterniond q(number(cells[5], where + " qw"), number(cells[6], where + " qx"), number(cells[7], where + " qy"),
                                 number(cells[8], where + " qz"));
            if (std::abs(q.norm() - 1) > 1e-3) throw Error(where + ": the arm's orientation is not a unit quaternion");
            a.orientation = q.normalized();
            a.moving = cells[9] == "1";
            r.arm = a;
        }
        rows_.push_back(r);
    }
    if (rows_.empty()) throw Error(dir + "/frames.csv: the recording has no frames");
    hasTruth_ = fs::exists(d / "gt" / "surfaces.csv");
    if (hasTruth_) {
        std::ifstream s(d / "gt" / "surfaces.csv");
        std::getline(s, line);
        const std::string where = (d / "gt" / "surfaces.csv").string();
        while (std::getline(s, line)) {
            auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
            if (c1 == std::string::npos || c2 == std::string::npos) continue;
            double id = number(line.substr(0, c1), where + " surface id");
            if (id < 0 || id > 65535 || id != std::floor(id)) throw Error(where + ": surface id '" + line.substr(0, c1) + "' is not 0-65535");
            surfaces_.push_back({uint16_t(id), surfaceClassFromName(line.substr(c1 + 1, c2 - c1 - 1)), line.substr(c2 + 1)});
        }
    }
}

std::optional<StereoFrame> RecordingSource::next() {
    if (next_ >= rows_.size()) return std::nullopt;
    const Row& r = rows_[next_++];
    fs::path d(dir_);
    std::string name = frameFileName(r.index);
    StereoFrame f;
    f.index = r.index;
    f.time_s = r.time;
    f.arm = r.arm;
    std::string lp = (d / "left" / name).string(), rp = (d / "right" / name).string();
    cv::Mat left = readImageFile(lp, cv::IMREAD_UNCHANGED), right = readImageFile(rp, cv::IMREAD_UNCHANGED);
    if (left.empty()) throw Error(lp + ": frame " + std::to_string(r.index) + " is missing or unreadable");
    if (right.empty()) throw Error(rp + ": frame " + std::to_string(r.index) + " is missing or unreadable");
    if (left.size() != right.size()) throw Error(rp + ": size differs from the left image of the same frame");
    if (left.size() != calib_.imageSize())
        throw Error(lp + ": image size differs from the recording's calib.yml");
    calib_.rectify(left, right, f.left, f.right);
    if (hasTruth_) {
        truth_ = GroundTruth::load((d / "gt" / "labels" / name).string(), (d / "gt" / "depth" / name).string());
        if (truth_.size() != left.size())
            throw Error((d / "gt" / "labels" / name).string() + ": the ground truth of frame " + std::to_string(r.index) +
                        " is not the size of its images");
    }
    return f;
}

}  // namespace heft::hw
