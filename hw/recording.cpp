#include "hw/recording.h"

#include "core/error.h"

#include <opencv2/core/eigen.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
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

RecordingSource::RecordingSource(const std::string& dir) : dir_(dir) {
    fs::path d(dir);
    if (!fs::is_directory(d)) throw Error(dir + ": recording folder not found");
    if (!fs::exists(d / "frames.csv")) throw Error(dir + ": not a recording (frames.csv is missing)");
    if (!fs::exists(d / "calib.yml")) throw Error(dir + ": not a recording (calib.yml is missing)");
    calib_ = StereoCalibration::load((d / "calib.yml").string());
    if (fs::exists(d / "meta.yml")) {
        cv::FileStorage m((d / "meta.yml").string(), cv::FileStorage::READ);
        if (!m["description"].empty()) m["description"] >> meta_.description;
        if (!m["frame_rate_hz"].empty()) m["frame_rate_hz"] >> meta_.frameRate_hz;
        cv::Mat R, t;
        if (!m["R_cw"].empty()) m["R_cw"] >> R;
        if (!m["t_cw"].empty()) m["t_cw"] >> t;
        if (R.rows == 3 && R.cols == 3) cv::cv2eigen(R, meta_.R_cw);
        if (t.total() == 3) cv::cv2eigen(t.reshape(1, 3), meta_.t_cw);
        if (!m["arm_speed_mps"].empty()) m["arm_speed_mps"] >> meta_.armSpeed_mps;
        cv::Mat lo, hi;
        if (!m["workspace_min_m"].empty()) m["workspace_min_m"] >> lo;
        if (!m["workspace_max_m"].empty()) m["workspace_max_m"] >> hi;
        if (lo.total() == 3 && hi.total() == 3) {
            Eigen::Vector3d a, b;
            cv::cv2eigen(lo.reshape(1, 3), a);
            cv::cv2eigen(hi.reshape(1, 3), b);
            meta_.workspace = Eigen::AlignedBox3d(a, b);
        }
    }
    std::ifstream csv(d / "frames.csv");
    std::string line;
    std::getline(csv, line);  // header
    int lineNo = 1;
    while (std::getline(csv, line)) {
        ++lineNo;
        if (line.empty()) continue;
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) cells.push_back(cell);
        Row r;
        try {
            if (cells.size() < 2) throw std::invalid_argument("short");
            r.index = std::stoll(cells[0]);
            r.time = std::stod(cells[1]);
            if (cells.size() >= 10 && !cells[2].empty()) {
                ArmState a;
                a.time_s = r.time;
                a.position_m = {std::stod(cells[2]), std::stod(cells[3]), std::stod(cells[4])};
                a.orientation = Eigen::Quaterniond(std::stod(cells[5]), std::stod(cells[6]), std::stod(cells[7]),
                                                   std::stod(cells[8]));
                a.moving = cells[9] == "1";
                r.arm = a;
            }
        } catch (const std::exception&) {
            throw Error(dir + "/frames.csv:" + std::to_string(lineNo) + ": malformed row '" + line + "'");
        }
        rows_.push_back(r);
    }
    if (rows_.empty()) throw Error(dir + "/frames.csv: the recording has no frames");
    hasTruth_ = fs::exists(d / "gt" / "surfaces.csv");
    if (hasTruth_) {
        std::ifstream s(d / "gt" / "surfaces.csv");
        std::getline(s, line);
        while (std::getline(s, line)) {
            auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
            if (c1 == std::string::npos || c2 == std::string::npos) continue;
            surfaces_.push_back({uint16_t(std::stoi(line.substr(0, c1))),
                                 surfaceClassFromName(line.substr(c1 + 1, c2 - c1 - 1)), line.substr(c2 + 1)});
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
    cv::Mat left = cv::imread(lp, cv::IMREAD_UNCHANGED), right = cv::imread(rp, cv::IMREAD_UNCHANGED);
    if (left.empty()) throw Error(lp + ": frame " + std::to_string(r.index) + " is missing or unreadable");
    if (right.empty()) throw Error(rp + ": frame " + std::to_string(r.index) + " is missing or unreadable");
    if (left.size() != right.size()) throw Error(rp + ": size differs from the left image of the same frame");
    if (left.size() != calib_.imageSize())
        throw Error(lp + ": image size differs from the recording's calib.yml");
    calib_.rectify(left, right, f.left, f.right);
    if (hasTruth_)
        truth_ = GroundTruth::load((d / "gt" / "labels" / name).string(), (d / "gt" / "depth" / name).string());
    return f;
}

}  // namespace heft::hw
