#include "core/db/object_database.h"
#include "core/io/json_text.h"
#include "core/db/database_check.h"

#include "core/db/object_database_statements.h"
#include "core/db/row_codec.h"
#include "core/db/schema.h"
#include "core/db/statement.h"
#include "core/error.h"
#include "core/teach/descriptor.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <random>
#include <set>

namespace heft::db {

using namespace rows;

std::string nowIso8601() {
    std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

// Every statement the database runs, prepared once per connection.
ObjectDatabase::ObjectDatabase(const std::string& path, Access access, int busyTimeout_ms) : path_(displayName(path)) {
    if (path_ != path)
        throw Error(path_ + ": the URI carries a password; give it in ~/.pgpass or PGPASSWORD instead (a command "
                            "line is visible to every user of the machine, and settings files are copied)");
    ConnectionOptions options;
    options.readOnly = access == Access::ReadOnly;
    options.busyTimeout_ms = busyTimeout_ms;
    db_ = openConnection(path, options);
    open(access);
}

ObjectDatabase::~ObjectDatabase() { st_.reset(); }

void ObjectDatabase::exec(const char* sql) { db_->exec(sql); }

void ObjectDatabase::open(Access access) {
    // Read-only probes first: a foreign store must not be touched.
    const SchemaStamp stamp = db_->stamp();
    const std::string kind = db_->dialect() == Dialect::SQLite ? "an SQLite database" : "a PostgreSQL database";
    if (!stamp.empty && !stamp.heft) throw Error(path_ + " is " + kind + " but not a Heft database (left untouched)");
    auto refuseNewer = [&](int version) {
        if (version > currentSchemaVersion())
            throw Error(path_ + " was written by a newer Heft (schema version " + std::to_string(version) +
                        ", this program reads up to " + std::to_string(currentSchemaVersion()) + "); left untouched");
    };
    refuseNewer(stamp.version);
    if (access == Access::ReadOnly) {
        if (stamp.empty) throw Error(path_ + " is empty, not a Heft database");
        if (stamp.version < currentSchemaVersion())
            throw Error(path_ + " has schema version " + std::to_string(stamp.version) + " (current " +
                        std::to_string(currentSchemaVersion()) + "): run `heft db migrate " + path_ +
                        "` to bring it up to date");
        st_ = std::make_unique<Statements>(db_.get());
        return;
    }
    db_->prepareForWrites();
    if (stamp.version < currentSchemaVersion()) {
        // All migrations in one transaction, under the writer lock, from the version read inside
        // it (another process may have migrated meanwhile): a failure leaves the old version.
        db_->beginWrite();
        try {
            const SchemaStamp locked = db_->stamp();
            if (!locked.empty && !locked.heft)
                throw Error(path_ + " is " + kind + " but not a Heft database (left untouched)");
            refuseNewer(locked.version);
            for (size_t k = size_t(locked.version); k < migrations().size(); ++k)
                db_->exec(migrationSql(k, db_->dialect()));
            db_->writeStamp(currentSchemaVersion());
            exec("INSERT INTO meta(key, value) VALUES('revision', '0') ON CONFLICT(key) DO NOTHING");
            db_->commit();
        } catch (...) {
            db_->rollback();
            throw;
        }
    }
    st_ = std::make_unique<Statements>(db_.get());
}

Dialect ObjectDatabase::dialect() const { return db_->dialect(); }

int ObjectDatabase::schemaVersion() const { return db_->stamp().version; }

int64_t ObjectDatabase::revision() const {
    auto s = st_->getMeta.use();
    s.bind(1, "revision");
    int64_t r = s.step() ? std::stoll(s.text(0)) : 0;
    return r;
}

void ObjectDatabase::bumpRevision() {
    st_->bumpRevision.run();
    // A database gets its id with its first change: a file built from another database (or from
    // a copy made before either changed) then never passes for this one's.
    std::random_device random;
    char id[33];
    std::snprintf(id, sizeof id, "%08x%08x%08x%08x", random(), random(), random(), random());
    st_->giveId.bind(1, std::string(id)).run();
}

ObjectDatabase::Identity ObjectDatabase::identity() const {
    ReadSnapshot snapshot(db_.get());  // the four of one committed state
    Identity out;
    out.revision = revision();
    auto id = st_->getMeta.use();
    id.bind(1, "database_id");
    if (id.step()) out.id = id.text(0);
    id.reset();
    auto last = st_->lastIds.use();
    if (last.step()) {
        out.lastSnapshot = last.isNull(0) ? 0 : last.integer(0);
        out.lastFeature = last.isNull(1) ? 0 : last.integer(1);
    }
    last.reset();
    return out;
}

std::vector<ObjectRecord> ObjectDatabase::objects() const {
    std::vector<ObjectRecord> out;
    auto s = st_->objects.use();
    const int cId = s.column("id"), cName = s.column("name"), cNotes = s.column("notes"), cCreated = s.column("created");
    while (s.step()) out.push_back({s.integer(cId), s.text(cName), s.text(cNotes), s.text(cCreated)});
    return out;
}

std::optional<ObjectRecord> ObjectDatabase::object(const std::string& name) const {
    auto s = st_->objectByName.use();
    s.bind(1, name);
    std::optional<ObjectRecord> out;
    if (s.step()) out = ObjectRecord{s.integer(s.column("id")), s.text(s.column("name")), s.text(s.column("notes")),
                                     s.text(s.column("created"))};
    return out;
}

bool ObjectDatabase::taught(const std::string& name) const {
    auto s = st_->taught.use();
    s.bind(1, name);
    bool t = s.step() && s.integer(0) > 0;
    return t;
}

void ObjectDatabase::renameObject(const std::string& from, const std::string& to) {
    if (to.empty()) throw Error("an object needs a name");
    if (!object(from)) throw Error(path_ + " holds no object named '" + from + "'");
    if (object(to)) throw Error(path_ + " already holds an object named '" + to + "'");
    Transaction t(*this);
    st_->renameObject.bind(1, to).bind(2, from).run();
    t.commit();
}

void ObjectDatabase::deleteObject(const std::string& name) {
    if (!object(name)) throw Error(path_ + " holds no object named '" + name + "'");
    Transaction t(*this);
    st_->deleteObject.bind(1, name).run();
    t.commit();
}

int64_t ObjectDatabase::ensureObject(const std::string& name, const std::string& notes, const std::string& created) {
    if (auto o = object(name)) return o->id;
    st_->insertObject.bind(1, name).bind(2, notes).bind(3, created).run();
    return db_->lastInsertId();
}

std::vector<SessionRecord> ObjectDatabase::sessions(bool withSnapshots) const {
    std::vector<SessionRecord> out;
    auto s = st_->sessions.use();
    const int cId = s.column("id"), cKind = s.column("kind"), cObject = s.column("object"), cSource = s.column("source");
    const int cParameters = s.column("parameters"), cStarted = s.column("started"), cEnded = s.column("ended");
    const int cFrames = s.column("frames"), cRate = s.column("frame_rate_hz");
    while (s.step()) {
        SessionRecord r;
        r.id = s.integer(cId), r.kind = sessionKindFromName(s.text(cKind)), r.object = s.text(cObject);
        r.source = s.text(cSource), r.parameters = s.text(cParameters), r.started = s.text(cStarted);
        r.ended = s.text(cEnded), r.frames = s.integer(cFrames), r.frameRate_hz = s.real(cRate);
        out.push_back(std::move(r));
    }
    s.reset();
    if (withSnapshots)
        for (auto& r : out) r.snapshots = snapshotsOf(r.id);
    return out;
}

std::optional<ArmFeatures> ObjectDatabase::armFeatures() const {
    auto m = st_->getMeta.use();
    m.bind(1, "arm_session");
    int64_t id = m.step() ? std::stoll(m.text(0)) : 0;
    m.reset();
    if (id == 0) return std::nullopt;
    std::string source;
    for (const auto& s : sessions(false))
        if (s.id == id) source = s.source;
    return armFeaturesFrom(snapshotsOf(id), source);
}

std::vector<TaughtObject> ObjectDatabase::taughtObjects() const {
    std::vector<TaughtObject> out;
    std::map<std::string, size_t> index;
    for (const auto& o : objects()) index[o.name] = out.size(), out.push_back({o.name, {}});
    for (const auto& s : sessions(false)) {
        if (!s.complete() || s.object.empty() || s.kind == SessionKind::Test) continue;
        auto snaps = snapshotsOf(s.id);
        TaughtObject& o = out[index.at(s.object)];
        if (!o.snapshots.empty() && !snaps.empty()) o.graspStarts.push_back(o.snapshots.size());  // one grasp a session
        for (auto& sn : snaps) o.snapshots.push_back(std::move(sn));
    }
    std::erase_if(out, [](const TaughtObject& o) { return o.snapshots.empty(); });
    return out;
}

void ObjectDatabase::updateLabels(const std::vector<TaughtObject>& objects, const std::function<void()>& precondition) {
    Transaction t(*this);
    if (precondition) precondition();
    auto u = st_->updateLabel.use();
    for (const auto& o : objects)
        for (const auto& s : o.snapshots) {
            if (s.id == 0) throw Error("updateLabels: snapshot " + std::to_string(s.number) + " is not stored");
            for (size_t i = 0; i < s.features.size(); ++i)
                u.bind(1, int64_t(s.features[i].label)).bind(2, int64_t(flagsOf(s.features[i]))).bind(3, s.id)
                    .bind(4, int64_t(i)).run();
        }
    t.commit();
}

std::optional<TaughtObject> ObjectDatabase::taughtObject(const std::string& name) const {
    for (auto& o : taughtObjects())
        if (o.name == name) return std::move(o);
    return std::nullopt;
}

cv::Mat ObjectDatabase::snapshotImage(int64_t snapshotId, int imreadFlags) const {
    auto q = st_->snapshotImage.use();
    q.bind(1, snapshotId);
    cv::Mat image;
    if (q.step()) {
        size_t bytes = 0;
        const void* b = q.blob(0, &bytes);
        image = unpng(b, bytes, imreadFlags);  // imdecode reads JPEG as well
    }
    return image;
}

std::vector<std::pair<int64_t, cv::Size>> ObjectDatabase::snapshotsWithImages() const {
    std::vector<std::pair<int64_t, cv::Size>> out;
    Statement q(db_.get(), "SELECT s.id, s.image_width, s.image_height FROM snapshots s JOIN snapshot_images i ON i.snapshot_id = s.id "
                     "ORDER BY s.id");
    while (q.step()) out.push_back({q.integer(0), cv::Size(int(q.integer(1)), int(q.integer(2)))});
    return out;
}

std::map<std::string, ObjectDatabase::Thumbnail> ObjectDatabase::thumbnails() const {
    std::map<std::string, Thumbnail> out;
    Statement q(db_.get(), "SELECT o.name, s.id, min(f.left_x), min(f.left_y), max(f.left_x), max(f.left_y), count(f.id) AS n, "
                     "s.image_width, s.image_height "
                     "FROM snapshots s JOIN snapshot_images i ON i.snapshot_id = s.id "
                     "JOIN sessions se ON s.session_id = se.id JOIN objects o ON se.object_id = o.id "
                     "LEFT JOIN features f ON f.snapshot_id = s.id AND f.label = ? "
                     "GROUP BY s.id ORDER BY o.id, se.ended IS NULL, se.id DESC, n DESC, s.number");
    q.bind(1, int(FeatureLabel::Object));
    while (q.step()) {
        if (out.count(q.text(0))) continue;  // the first row per object wins
        Thumbnail t{q.integer(1), {}, cv::Size(int(q.integer(7)), int(q.integer(8)))};
        if (q.integer(6) > 0) {
            float x0 = float(q.real(2)), y0 = float(q.real(3));
            t.objectBox_px = cv::Rect2f(x0, y0, float(q.real(4)) - x0, float(q.real(5)) - y0);
        }
        out.emplace(q.text(0), t);
    }
    return out;
}

void ObjectDatabase::applyReview(const std::vector<SnapshotReview>& edits) {
    Transaction t(*this);
    for (const auto& e : edits) {
        auto q = st_->snapshotSession.use();
        q.bind(1, e.snapshotId);
        if (!q.step()) {
            throw Error(path_ + ": no snapshot " + std::to_string(e.snapshotId) + " (nothing was changed)");
        }
        int64_t session = q.integer(0), number = q.integer(1);
        q.reset();
        if (e.drop) {
            st_->deleteSnapshot.bind(1, e.snapshotId).run();
            st_->negateLater.bind(1, session).bind(2, number).run();
            st_->shiftDown.bind(1, session).run();
            continue;
        }
        for (const auto& [ordinal, label] : e.labels) {
            // The feature's stage verdicts stay as they were; the operator's label wins over them.
            Statement flags(db_.get(), "SELECT flags FROM features WHERE snapshot_id = ? AND ordinal = ?");
            flags.bind(1, e.snapshotId).bind(2, int64_t(ordinal));
            if (!flags.step())
                throw Error(path_ + ": snapshot " + std::to_string(e.snapshotId) + " has no feature " +
                            std::to_string(ordinal) + " (nothing was changed)");
            int64_t f = flags.integer(0) | kOperatorSet;
            st_->updateLabel.bind(1, int64_t(label)).bind(2, f).bind(3, e.snapshotId).bind(4, int64_t(ordinal)).run();
        }
    }
    t.commit();
}

ObjectFeatureSet ObjectDatabase::objectFeatures() const {
    ReadSnapshot snapshot(db_.get());  // features, arm, poses and pictures of one committed state
    ObjectFeatureSet out;
    std::map<int64_t, int> objectIndex;
    std::vector<float> values;
    auto s = st_->objectFeatures.use();
    // Columns by name, looked up once (the SELECT is in object_database_statements.h).
    const int cObjectId = s.column("object_id"), cObject = s.column("object"), cSnapshot = s.column("snapshot_id");
    const int cSession = s.column("session_id"), cTrajectory = s.column("trajectory"), cWidth = s.column("image_width");
    const int cHeight = s.column("image_height"), cX = s.column("left_x"), cY = s.column("left_y"), cSize = s.column("size");
    const int cPx = s.column("x"), cPy = s.column("y"), cPz = s.column("z");
    const int cDescriptor = s.column("descriptor"), cLength = s.column("descriptor_len");
    while (s.step()) {
        int64_t oid = s.integer(cObjectId);
        auto [it, added] = objectIndex.emplace(oid, int(out.objectNames.size()));
        if (added) out.objectNames.push_back(s.text(cObject));
        out.objectOf.push_back(it->second);
        out.snapshotOf.push_back(s.integer(cSnapshot));
        if (out.snapshotOf.size() == 1 || out.snapshotOf.back() != out.snapshotOf[out.snapshotOf.size() - 2])
            out.graspOf.emplace(out.snapshotOf.back(), s.integer(cSession));
        out.pointOf.push_back(s.integer(cSession) << 32 ^ s.integer(cTrajectory));
        out.imageSizeOf.emplace_back(int(s.integer(cWidth)), int(s.integer(cHeight)));
        out.keypoints.emplace_back(float(s.real(cX)), float(s.real(cY)));
        out.sizes_px.push_back(s.isNull(cSize) ? 0.f : float(s.real(cSize)));
        auto orNan = [&](int c) { return s.isNull(c) ? NAN : float(s.real(c)); };
        out.positions_m.emplace_back(orNan(cPx), orNan(cPy), orNan(cPz));
        size_t bytes = 0;
        const void* blob = s.blob(cDescriptor, &bytes);
        int n = int(s.integer(cLength));
        if (!descriptorBlobFits(n, bytes))
            throwDescriptorBlob(path_ + ": snapshot " + std::to_string(s.integer(cSnapshot)) + ", a feature", n, bytes);
        size_t at = values.size();
        values.resize(at + size_t(n));
        decodeDescriptor(blob, bytes, n, values.data() + at);
    }
    s.reset();
    out.descriptors = cv::Mat(int(out.objectOf.size()), kSiftDescriptorSize, CV_32F);
    if (!values.empty()) std::memcpy(out.descriptors.data, values.data(), values.size() * sizeof(float));
    if (auto arm = armFeatures()) out.negatives = arm->descriptors;
    auto p = st_->objectPoses.use();
    while (p.step()) out.cameraFromGripperOf.emplace(p.integer(0), poseFrom(p, 1));
    p.reset();
    const std::set<int64_t> views(out.snapshotOf.begin(), out.snapshotOf.end());
    auto pictures = st_->imageViewPictures.use();
    while (pictures.step()) {
        if (!views.count(pictures.integer(0))) continue;
        size_t bytes = 0;
        const auto* b = static_cast<const unsigned char*>(pictures.blob(1, &bytes));
        out.pictureOf[pictures.integer(0)].assign(b, b + bytes);
    }
    pictures.reset();
    return out;
}

DatabaseInfo ObjectDatabase::info() const {
    DatabaseInfo i;
    i.schemaVersion = schemaVersion();
    auto count = [&](const char* sql) {
        Statement q(db_.get(), sql);
        return q.step() ? q.integer(0) : int64_t(0);
    };
    i.objects = count("SELECT count(*) FROM objects");
    i.sessions = count("SELECT count(*) FROM sessions");
    i.incompleteSessions = count("SELECT count(*) FROM sessions WHERE ended IS NULL");
    i.snapshots = count("SELECT count(*) FROM snapshots");
    i.posedSnapshots = count("SELECT count(*) FROM snapshot_poses");
    i.features = count("SELECT count(*) FROM features");
    i.objectFeatures = count("SELECT count(*) FROM features f JOIN snapshots s ON f.snapshot_id = s.id JOIN sessions "
                             "se ON s.session_id = se.id WHERE f.label = 1 AND se.object_id IS NOT NULL");
    i.armSession = count("SELECT coalesce((SELECT CAST(value AS INTEGER) FROM meta WHERE key = 'arm_session'), 0)");
    i.armFeatures = count("SELECT count(*) FROM features f JOIN snapshots s ON f.snapshot_id = s.id WHERE f.label = 0 "
                          "AND s.session_id = (SELECT CAST(value AS INTEGER) FROM meta WHERE key = 'arm_session')");
    i.testImages = count("SELECT count(*) FROM test_images");
    i.labelledImages = count("SELECT count(*) FROM test_labels");
    i.experiments = count("SELECT count(*) FROM experiments");
    i.rgbdViews = count("SELECT count(*) FROM rgbd_views");
    Statement per(db_.get(), "SELECT o.name, (SELECT count(*) FROM sessions WHERE object_id = o.id), (SELECT count(*) FROM "
                       "snapshots s JOIN sessions se ON s.session_id = se.id WHERE se.object_id = o.id), (SELECT "
                       "count(*) FROM features f JOIN snapshots s ON f.snapshot_id = s.id JOIN sessions se ON "
                       "s.session_id = se.id WHERE se.object_id = o.id AND f.label = 1) FROM objects o ORDER BY o.id");
    while (per.step()) i.perObject.push_back({per.text(0), per.integer(1), per.integer(2), per.integer(3)});
    i.fileBytes = db_->storedBytes();
    return i;
}

std::vector<std::string> ObjectDatabase::check() const {
    std::vector<std::string> problems;
    if (db_->dialect() == Dialect::SQLite) {  // PostgreSQL enforces both on every write
        {
            Statement q(db_.get(), "PRAGMA integrity_check");
            while (q.step())
                if (q.text(0) != "ok") problems.push_back("integrity: " + q.text(0));
        }
        Statement q(db_.get(), "PRAGMA foreign_key_check");
        while (q.step()) problems.push_back("foreign key: a row of " + q.text(0) + " refers to a missing " + q.text(2));
    }
    for (auto& p : rowProblems(*db_)) problems.push_back(std::move(p));
    return problems;
}

DatabaseContents ObjectDatabase::contents() const {
    ReadSnapshot snapshot(db_.get());  // one consistent state, whatever other processes commit meanwhile
    DatabaseContents c;
    c.objects = objects();
    c.sessions = sessions(true);
    c.armSession = info().armSession;
    c.testImages = testImages(true);
    c.experiments = experiments();
    c.rgbdViews = rgbdViews(true);
    return c;
}

void ObjectDatabase::import(const DatabaseContents& c) {
    try {
        importRows(c);
    } catch (const Error& e) {
        if (std::string_view(e.what()).rfind(path_, 0) == 0) throw;
        throw Error(path_ + ": nothing was imported: " + e.what());
    }
}

int64_t ObjectDatabase::insertSession(const SessionRecord& s) {
    if ((s.kind == SessionKind::ArmTraining) != s.object.empty() && s.kind != SessionKind::Test)
        throw Error("session " + std::to_string(s.id) + " (" + sessionKindName(s.kind) +
                    ") and its object do not go together");
    auto q = st_->insertSession.use();
    q.bind(1, sessionKindName(s.kind));
    if (s.object.empty()) q.bindNull(2);
    else q.bind(2, ensureObject(s.object, "", nowIso8601()));
    q.bind(3, s.source).bind(4, s.parameters).bind(5, s.started);
    if (s.ended.empty()) q.bindNull(6);
    else q.bind(6, s.ended);
    q.bind(7, s.frames).bind(8, s.frameRate_hz).run();
    int64_t id = db_->lastInsertId();
    for (const auto& snap : s.snapshots) insertSnapshot(id, snap);
    return id;
}

void ObjectDatabase::refuseBrokenRows(const std::string& what) {
    if (auto problems = rowProblems(*db_); !problems.empty()) {
        std::string list;
        for (size_t k = 0; k < problems.size() && k < 5; ++k) list += "\n  " + problems[k];
        if (problems.size() > 5) list += "\n  ... (" + std::to_string(problems.size() - 5) + " more)";
        throw Error(path_ + ": nothing was " + what + ": the result would break " + std::to_string(problems.size()) +
                    " of Heft's invariants:" + list);
    }
}

void ObjectDatabase::importRows(const DatabaseContents& c) {
    Transaction t(*this);
    for (const auto& o : c.objects) ensureObject(o.name, o.notes, o.created);
    int64_t armSession = 0;
    for (const auto& s : c.sessions) {
        int64_t id = insertSession(s);
        if (c.armSession != 0 && s.id == c.armSession && armSession == 0) armSession = id;  // 0: none
    }
    if (armSession != 0 && info().armSession == 0)
        st_->setMeta.bind(1, "arm_session").bind(2, std::to_string(armSession)).run();
    for (const auto& img : c.testImages) insertTestImage(img, freeTestImageName(img.name));
    for (const auto& e : c.experiments)
        st_->insertExperiment.bind(1, e.name).bind(2, e.created).bind(3, e.parameters).bind(4, e.result).run();
    for (const auto& v : c.rgbdViews) insertRgbdView(v);
    // The rows `db check` would reject are refused here, before anything is committed.
    refuseBrokenRows("imported");
    t.commit();
}

}  // namespace heft::db
