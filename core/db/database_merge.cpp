// `heft db merge`: what other databases hold and this one does not, added in one transaction
// (ObjectDatabase::merge; the identity rules below say what counts as held already).
#include "core/db/object_database.h"
#include "core/db/object_database_statements.h"
#include "core/db/statement.h"
#include "core/error.h"

#include <opencv2/core.hpp>

#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace heft::db {

namespace {

// A session's identity across databases, which merge goes by: what it was (kind, object, source,
// parameters) and when (started and ended, to the second), with its frame count and rate. All of
// it has been stored since schema version 1 and export, import and merge carry it unchanged, so it
// recognises the copies that earlier merges made, before this rule existed, too; a new uid column
// would need a migration and would not. Not the id (every import renumbers) and not the snapshots
// or labels: refinement and the operator's review change those in the target after a merge, and it
// is still the same session. Two sessions that share all of it (one object taught from one source
// with the same parameters, started and ended in the same seconds, over as many frames) are told
// apart by count: merge leaves as many as the larger of target and source holds. A session that
// has not ended has no identity yet: its end, frames and snapshots still change.
std::string sessionIdentity(const SessionRecord& s) {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.17g", s.frameRate_hz);
    std::string key;
    for (const std::string& part : {std::string(sessionKindName(s.kind)), s.object, s.source, s.parameters, s.started,
                                    s.ended, std::to_string(s.frames), std::string(rate)})
        key += part, key += '\x1f';
    return key;
}

bool samePixels(const cv::Mat& a, const cv::Mat& b) {
    if (a.size() != b.size() || a.type() != b.type()) return false;
    return a.empty() || cv::norm(a, b, cv::NORM_INF) == 0;
}

// A test image the target holds under its own name or, where that was taken, as "name #k".
bool sameTestImage(const TestImage& held, const TestImage& t) {
    bool named = held.name == t.name;
    if (!named && held.name.rfind(t.name + " #", 0) == 0) {
        const std::string k = held.name.substr(t.name.size() + 2);
        named = !k.empty() && k.find_first_not_of("0123456789") == std::string::npos;
    }
    return named && held.source == t.source && held.calibration == t.calibration && samePixels(held.left, t.left) &&
           samePixels(held.right, t.right);  // not the labels: the operator may have relabelled it since
}

bool sameRgbdView(const RgbdViewRecord& a, const RgbdViewRecord& b) {
    return a.object == b.object && a.created == b.created && a.source == b.source && a.orientation == b.orientation &&
           a.x_m == b.x_m && a.y_m == b.y_m && a.z_m == b.z_m && samePixels(a.gray, b.gray) &&
           samePixels(a.color, b.color);
}

bool sameExperiment(const ExperimentRecord& a, const ExperimentRecord& b) {
    return a.name == b.name && a.created == b.created && a.parameters == b.parameters && a.result == b.result;
}

// The first of `held` not yet matched that `same` accepts; marks it matched.
template <class T, class Same>
bool matchOne(const std::vector<T>& held, std::vector<bool>& matched, const T& x, Same same) {
    for (size_t k = 0; k < held.size(); ++k)
        if (!matched[k] && same(held[k], x)) {
            matched[k] = true;
            return true;
        }
    return false;
}

}  // namespace

MergeReport ObjectDatabase::merge(const std::vector<MergeSource>& sources) {
    MergeReport report;
    Transaction t(*this);
    // What the target holds: sessions by identity, the rest as records to compare.
    std::map<std::string, std::vector<int64_t>> held;
    for (const auto& s : sessions(false))
        if (s.complete()) held[sessionIdentity(s)].push_back(s.id);
    std::vector<TestImage> images = testImages(true);
    std::vector<ExperimentRecord> results = experiments();
    std::vector<RgbdViewRecord> views = rgbdViews(false);
    int64_t armSession = 0;
    {
        Statement q(db_.get(), "SELECT coalesce((SELECT CAST(value AS INTEGER) FROM meta WHERE key = 'arm_session'), 0)");
        if (q.step()) armSession = q.integer(0);
    }
    bool changed = false;
    for (const auto& src : sources) {
        const DatabaseContents& c = src.contents;
        try {
            // Each record of the target answers for at most one of this source's: a source holding a
            // session twice leaves it twice, merged once or again.
            std::map<std::string, size_t> matched;
            std::set<std::string> skippedOnly;  // objects of which the source holds only unfinished sessions
            for (const auto& s : c.sessions)
                if (!s.complete() && !s.object.empty()) skippedOnly.insert(s.object);
            for (const auto& s : c.sessions)
                if (s.complete()) skippedOnly.erase(s.object);
            for (const auto& v : c.rgbdViews) skippedOnly.erase(v.object);
            for (const auto& o : c.objects)
                if (!skippedOnly.count(o.name) && !object(o.name))
                    ensureObject(o.name, o.notes, o.created), changed = true;
            for (const auto& s : c.sessions) {
                if (!s.complete()) {
                    report.notes.push_back(
                        src.name + ": session " + std::to_string(s.id) + " (" + sessionKindName(s.kind) +
                        (s.object.empty() ? "" : " of '" + s.object + "'") + ", started " + s.started + ", " +
                        std::to_string(s.snapshots.size()) +
                        " snapshots) has not ended (another process is still writing it, or it was stopped before "
                        "it ended): not copied; merge again once it has ended");
                    continue;
                }
                const std::string key = sessionIdentity(s);
                std::vector<int64_t>& ids = held[key];
                size_t& m = matched[key];
                int64_t id = 0;
                if (m < ids.size()) {
                    id = ids[m];
                    ++report.alreadyHere;
                } else {
                    id = insertSession(s);
                    ids.push_back(id);
                    ++report.sessions, report.snapshots += int64_t(s.snapshots.size()), changed = true;
                }
                ++m;
                if (s.id == c.armSession && armSession == 0) {  // the target had none: the first source's
                    st_->setMeta.bind(1, "arm_session").bind(2, std::to_string(id)).run();
                    armSession = id, changed = true;
                }
            }
            std::vector<bool> imageMatched(images.size()), resultMatched(results.size()), viewMatched(views.size());
            for (const auto& img : c.testImages) {
                if (matchOne(images, imageMatched, img, sameTestImage)) {
                    ++report.alreadyHere;
                    continue;
                }
                TestImage copy = img;
                copy.name = freeTestImageName(img.name);
                insertTestImage(img, copy.name);
                images.push_back(std::move(copy)), imageMatched.push_back(true);
                ++report.testImages, changed = true;
            }
            for (const auto& e : c.experiments) {
                if (matchOne(results, resultMatched, e, sameExperiment)) {
                    ++report.alreadyHere;
                    continue;
                }
                st_->insertExperiment.bind(1, e.name).bind(2, e.created).bind(3, e.parameters).bind(4, e.result).run();
                results.push_back(e), resultMatched.push_back(true);
                ++report.experiments, changed = true;
            }
            for (const auto& v : c.rgbdViews) {
                if (matchOne(views, viewMatched, v, sameRgbdView)) {
                    ++report.alreadyHere;
                    continue;
                }
                insertRgbdView(v);
                views.push_back(v), viewMatched.push_back(true);
                ++report.rgbdViews, changed = true;
            }
        } catch (const Error& e) {
            throw Error(path_ + ": nothing was merged: " + src.name + ": " + e.what());
        }
    }
    if (!changed) return report;  // rolled back: not even the revision moves
    refuseBrokenRows("merged");
    t.commit();
    return report;
}

}  // namespace heft::db
