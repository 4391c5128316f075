#pragma once
// The object feature database: one SQLite file (WAL, foreign keys on) or a PostgreSQL database
// (a lab's shared store) holding objects, teaching sessions, snapshots and their features, the
// arm feature database, test sets with ground-truth labels and experiment results. This class
// owns the connection (core/db/sql_connection.h) and every prepared statement.
//
// Every write that belongs together is one transaction: a snapshot with its features, the end of
// a session with the removal of the sessions it replaces, a refinement's relabelling, an import.
// A killed writer loses at most the transaction in flight.
//
// Opening refuses, without changing the file: a file that is not SQLite, an SQLite file that is
// not a Heft database, a Heft database newer than this program. A database locked by another
// writer is waited for (busy timeout), then refused with a message saying so.
//
// Threads: one ObjectDatabase belongs to one thread at a time (its prepared statements are shared
// state); several threads or processes each open their own on the same file, and SQLite's WAL
// and busy timeout serialise their writes. The teaching session writes from the engine thread
// while the window reads through another ObjectDatabase of its own.
#include "core/io/column.h"
#include "core/db/records.h"
#include "core/teach/arm_database.h"
#include "core/teach/refiner.h"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace heft::db {

class Statement;
class SqlConnection;
enum class Dialect;

struct LabelWrite {
    int64_t imageId = 0;
    cv::Mat labels;  // CV_8U, the image's size
    std::map<int, LabelClass> classes;
    std::string labelledBy;
};

// The operator's verdict on one stored snapshot: labels by feature ordinal, or drop it whole.
struct SnapshotReview {
    int64_t snapshotId = 0;
    std::vector<std::pair<int, FeatureLabel>> labels;
    bool drop = false;
};

struct DatabaseInfo {
    int schemaVersion = 0;
    int64_t objects = 0, sessions = 0, incompleteSessions = 0, snapshots = 0, features = 0;
    int64_t posedSnapshots = 0;  // of the snapshots, those with the gripper pose (an object model's frame)
    int64_t objectFeatures = 0, armFeatures = 0, testImages = 0, labelledImages = 0, experiments = 0;
    int64_t rgbdViews = 0;
    int64_t fileBytes = 0;
    int64_t armSession = 0;
    struct Object {
        std::string name;
        int64_t sessions = 0, snapshots = 0, objectFeatures = 0;
    };
    std::vector<Object> perObject;
};

// All object-labelled features of the complete sessions, as recognition needs them.
struct ObjectFeatureSet {
    std::vector<std::string> objectNames;  // index = object index below
    cv::Mat descriptors;                   // CV_32F x 128
    // Per row; a column views a mapped feature store's section when opened from one (column.h).
    Column<int> objectOf;
    Column<int64_t> snapshotOf;            // snapshot id (a rigid view of the object)
    Column<int64_t> pointOf;               // one id per physical point (session, trajectory)
    Column<cv::Point2f> keypoints;         // left image positions
    Column<float> sizes_px;                // the keypoint's diameter in its image (0: unknown)
    Column<Eigen::Vector3f> positions_m;   // left camera frame; NaN for image-learned features
    Column<cv::Size> imageSizeOf;          // the snapshot's image size
    cv::Mat negatives;  // CV_32F x 128: features known to be no object's (the arm database), may be empty
    // Snapshot id -> the gripper pose the arm reported then (left camera frame), where known: the
    // recognizer places those snapshots in their object's own frame (recog.object_frame).
    std::map<int64_t, Eigen::Isometry3d> cameraFromGripperOf;
    // Snapshot id -> its grasp: the teaching session it was taken in (the arm grips the object
    // once per session, so the gripper's frame is the object's only within one). Absent: one grasp.
    std::map<int64_t, int64_t> graspOf;
    // Snapshot id -> the learned image of an image-learned view (JPEG as stored), for the
    // recognizer's layout check (core/recog/layout.h); views learned with a mask have none.
    std::map<int64_t, std::vector<unsigned char>> pictureOf;
};

// One database a merge reads: its path (for the messages) and what it holds.
struct MergeSource {
    std::string name;
    DatabaseContents contents;
};

// What a merge did: what it copied, what the target already held, what it left out and why.
struct MergeReport {
    int64_t sessions = 0, snapshots = 0, testImages = 0, experiments = 0, rgbdViews = 0;  // copied
    int64_t alreadyHere = 0;          // records the target held already (an earlier merge of the same source)
    std::vector<std::string> notes;   // one line per session left out
};

class ObjectDatabase {
public:
    enum class Access { ReadOnly, ReadWrite };  // ReadWrite creates a missing file
    // `path`: an SQLite file, or a PostgreSQL server's URI (postgresql://..., see sql_connection.h).
    ObjectDatabase(const std::string& path, Access access, int busyTimeout_ms = 5000);
    ~ObjectDatabase();
    ObjectDatabase(const ObjectDatabase&) = delete;
    ObjectDatabase& operator=(const ObjectDatabase&) = delete;

    const std::string& path() const { return path_; }  // a URI without its password
    Dialect dialect() const;
    int schemaVersion() const;
    // Bumped by every committed change (of this or another connection): recognition indexes
    // built at one revision stay valid until it changes.
    int64_t revision() const;
    // What a file built from this database at one moment is checked against (the recognizer's
    // feature store): its revision, a random id it got at its first change (empty for one not
    // changed since), and its newest snapshot and feature ids. Each an indexed lookup, no scan.
    struct Identity {
        std::string id;
        int64_t revision = 0, lastSnapshot = 0, lastFeature = 0;
        bool operator==(const Identity&) const = default;
    };
    Identity identity() const;

    // Objects
    std::vector<ObjectRecord> objects() const;
    std::optional<ObjectRecord> object(const std::string& name) const;
    // True when the object has a complete session (it has been taught).
    bool taught(const std::string& name) const;
    void renameObject(const std::string& from, const std::string& to);
    void deleteObject(const std::string& name);

    // Sessions, snapshot by snapshot. beginSession creates the object if needed.
    int64_t beginSession(SessionKind kind, const std::string& object, const std::string& source,
                         const std::string& parametersJson);
    int64_t addSnapshot(int64_t sessionId, const Snapshot& snapshot);
    // What a session's source turned out to be once it started (a live rig's measured camera-arm
    // offset); the rest of the session is unchanged.
    void describeSession(int64_t sessionId, const std::string& source);
    // What ending a session does to the object's other sessions, in the same transaction: keep
    // them as they are, delete them (the new session replaces them), or join them (incomplete ones
    // are marked complete: a resumed object keeps the snapshots of its interrupted sessions).
    enum class OtherSessions { Keep, Replace, Join };
    // Marks the session complete and treats the object's other sessions as `others` says (arm
    // training has none). An arm-training session becomes the active arm feature database.
    void endSession(int64_t sessionId, int64_t frames, double frameRate_hz, OtherSessions others);
    // A whole session built outside the engine (learn-image, an experiment's databases), ended
    // as endSession ends one: one transaction, all of it or nothing.
    struct StoredSession {
        SessionKind kind = SessionKind::ObjectTeaching;
        std::string object, source, parameters;
        int64_t frames = 0;
        double frameRate_hz = 0;
    };
    int64_t storeSession(const StoredSession& session, const std::vector<Snapshot>& snapshots, OtherSessions others);
    // Several whole sessions (a batch of learned images) in one transaction, each ended as
    // storeSession ends one.
    struct SessionToStore {
        StoredSession session;
        std::vector<Snapshot> snapshots;
    };
    void storeSessions(const std::vector<SessionToStore>& sessions, OtherSessions others);
    std::vector<SessionRecord> sessions(bool withSnapshots) const;

    // The active arm feature database (its Arm-labelled features), if any.
    std::optional<ArmFeatures> armFeatures() const;
    // The complete object sessions' snapshots, one TaughtObject per object (snapshots carry ids).
    std::vector<TaughtObject> taughtObjects() const;
    // Writes the labels and refinement flags of these snapshots' features back (one transaction).
    // `precondition` runs inside the write transaction, before anything is written: it throws to
    // refuse (what it read cannot change before the write).
    void updateLabels(const std::vector<TaughtObject>& objects, const std::function<void()>& precondition = {});
    // One object's complete sessions' snapshots (with their images), if it is taught.
    std::optional<TaughtObject> taughtObject(const std::string& name) const;
    // A snapshot's left image (empty when none was kept); imreadFlags as cv::imdecode's, e.g.
    // cv::IMREAD_REDUCED_COLOR_4 for a quarter-size thumbnail decoded at a quarter of the cost.
    cv::Mat snapshotImage(int64_t snapshotId, int imreadFlags) const;
    // Per object, the snapshot to show it by: of its newest complete session (an incomplete one
    // when it has none), the one with an image and the most object features, and the box those
    // features cover in it (empty when none).
    struct Thumbnail {
        int64_t snapshotId = 0;
        cv::Rect2f objectBox_px;  // in the snapshot's pixels
        cv::Size imageSize;       // the snapshot's (its kept image may be smaller: learn-image keeps 512 px)
    };
    std::map<std::string, Thumbnail> thumbnails() const;
    // Every snapshot that kept an image, with the size it was taken at (no features are read).
    std::vector<std::pair<int64_t, cv::Size>> snapshotsWithImages() const;
    // The operator's review of snapshots, in one transaction: labels set by hand (kept over every
    // stage's verdict, refinement included) and snapshots dropped (the others renumbered).
    void applyReview(const std::vector<SnapshotReview>& edits);
    ObjectFeatureSet objectFeatures() const;

    // Test sets and experiments
    int64_t addTestImage(const TestImage& image);
    void setLabels(int64_t imageId, const cv::Mat& labels, const std::map<int, LabelClass>& classes,
                   const std::string& labelledBy);
    // Several images' labels in one transaction; each mask must have its image's size.
    void setLabels(const std::vector<LabelWrite>& writes);
    std::vector<TestImage> testImages(bool withPixels = true) const;
    int64_t addExperiment(const std::string& name, const std::string& parametersJson, const std::string& resultJson);
    std::vector<ExperimentRecord> experiments() const;

    // RGB-D views (paper 2): added in one transaction each (the object is created if needed).
    // Throws heft::Error for a view without keypoints or with descriptors of the wrong width.
    int64_t addRgbdView(const RgbdViewRecord& view);
    std::vector<RgbdViewRecord> rgbdViews(bool withImages = false) const;

    // Whole-database operations
    DatabaseInfo info() const;
    // SQLite's integrity and foreign-key checks and Heft's own invariants; empty when all hold.
    std::vector<std::string> check() const;
    DatabaseContents contents() const;
    // Adds everything in `contents` (objects by name: sessions of an object already here are
    // added to it) in one transaction. The arm database becomes `contents`' when this has none.
    void import(const DatabaseContents& contents);
    // Adds, in one transaction, what the sources hold and this database does not hold yet, so that
    // merging the same source twice leaves the database as merging it once did. Only sessions that
    // ended are copied: one without an end is being written by another process, or was stopped or
    // killed before it ended, and the database does not tell the two apart (see sessionIdentity in
    // object_database.cpp); each is named in the report's notes. Nothing is committed when nothing
    // is new, or when the result would break one of `check`'s row invariants.
    MergeReport merge(const std::vector<MergeSource>& sources);

private:
    struct Statements;
    class Transaction;
    void open(Access access);
    void exec(const char* sql);
    void bumpRevision();
    int64_t insertSnapshot(int64_t sessionId, const Snapshot& snapshot);
    // The rows of beginSession and endSession, inside the caller's transaction.
    int64_t openSessionRow(SessionKind kind, const std::string& object, const std::string& source, const std::string& parametersJson);
    void closeSessionRow(int64_t sessionId, int64_t frames, double frameRate_hz, OtherSessions others);
    void importRows(const DatabaseContents& contents);  // import()'s transaction
    void refuseBrokenRows(const std::string& what);     // throws when rowProblems finds any
    int64_t insertSession(const SessionRecord& s);
    int64_t insertTestImage(const TestImage& image, const std::string& name);
    std::string freeTestImageName(const std::string& name) const;  // name, or "name #k" where it is taken
    void insertRgbdView(const RgbdViewRecord& view);
    int64_t ensureObject(const std::string& name, const std::string& notes, const std::string& created);
    std::vector<Snapshot> snapshotsOf(int64_t sessionId) const;

    std::string path_;
    std::unique_ptr<SqlConnection> db_;
    std::unique_ptr<Statements> st_;
};

}  // namespace heft::db
