#include "core/db/database_check.h"

#include "core/db/statement.h"

#include <opencv2/imgcodecs.hpp>
#include <nlohmann/json.hpp>

#include <cmath>

namespace heft::db {

namespace {

cv::Mat decode(const Statement& q, int col, int flags) {
    size_t bytes = 0;
    const void* b = q.blob(col, &bytes);
    if (!b || bytes == 0) return {};
    return cv::imdecode(cv::Mat(1, int(bytes), CV_8U, const_cast<void*>(b)), flags);
}

// The numeric columns of a table, as the store declares them (the primary key, the row id, aside).
struct NumericColumn {
    std::string name;
    bool integer;
    int64_t broken = 0;
};
std::vector<NumericColumn> numericColumns(SqlConnection& db, const std::string& table) {
    std::vector<NumericColumn> columns;
    if (db.dialect() == Dialect::SQLite) {
        Statement info(&db, "PRAGMA table_info(" + table + ")");
        while (info.step()) {
            const std::string type = info.text(2);
            if (info.integer(5) == 0 && (type == "INTEGER" || type == "REAL")) columns.push_back({info.text(1), type == "INTEGER"});
        }
    } else {
        // Whole numbers are the column type's there; only a double can hold what no reader takes.
        Statement info(&db, "SELECT column_name FROM information_schema.columns WHERE table_schema = current_schema() "
                            "AND table_name = ? AND data_type = 'double precision' ORDER BY ordinal_position");
        info.bind(1, table);
        while (info.step()) columns.push_back({info.text(0), false});
    }
    return columns;
}

// Numbers as the readers take them: sqlite3_column_double reads text or a blob as 0, and SQLite
// stores 1e999 as infinity (PostgreSQL takes 'Infinity' and 'NaN'), which export writes as null
// and import refuses. Every INTEGER column of these tables must hold a whole number and every
// REAL column a finite one (or NULL where the column allows it); each broken cell is named by
// table, row id and column, the first few per column (a file broken throughout would otherwise
// print one line per row).
void numericCells(SqlConnection& db, std::vector<std::string>& problems) {
    constexpr int64_t kShownPerColumn = 10;
    const bool sqlite = db.dialect() == Dialect::SQLite;
    for (const char* table : {"sessions", "snapshots", "features", "snapshot_poses", "rgbd_views", "test_images"}) {
        std::vector<NumericColumn> columns = numericColumns(db, table);
        if (columns.empty()) continue;
        const std::string rowId = sqlite ? "rowid" : std::string(table) == "snapshot_poses" ? "snapshot_id" : "id";
        std::string select = "SELECT " + rowId, where;
        for (const auto& c : columns) {
            const std::string q = "\"" + c.name + "\"";
            select += ", " + q;
            where += std::string(where.empty() ? "" : " OR ") +
                     (!sqlite    ? q + " IN ('Infinity', '-Infinity', 'NaN')"
                      : c.integer ? "typeof(" + q + ") NOT IN ('integer', 'null')"
                                  : "typeof(" + q + ") NOT IN ('integer', 'real', 'null') OR (typeof(" + q +
                                        ") = 'real' AND abs(" + q + ") = 9e999)");
        }
        Statement q(&db, select + " FROM " + table + " WHERE " + where + " ORDER BY " + rowId);
        while (q.step()) {
            for (size_t k = 0; k < columns.size(); ++k) {
                const int col = int(k) + 1;
                NumericColumn& c = columns[k];
                std::string what;
                switch (q.type(col)) {
                case ColumnType::Text: what = "text '" + q.text(col).substr(0, 40) + "'"; break;
                case ColumnType::Blob: {
                    size_t bytes = 0;
                    q.blob(col, &bytes);
                    what = "a blob of " + std::to_string(bytes) + " bytes";
                    break;
                }
                case ColumnType::Real:
                    if (std::isinf(q.real(col))) what = q.real(col) > 0 ? "infinity" : "minus infinity";
                    else if (std::isnan(q.real(col))) what = "not a number";
                    else if (c.integer) what = "the fraction " + std::to_string(q.real(col));
                    break;
                default: break;
                }
                if (what.empty()) continue;
                if (++c.broken <= kShownPerColumn)
                    problems.push_back(std::string(table) + " row " + std::to_string(q.integer(0)) + ", column " +
                                       c.name + ": " + what + " where " + (c.integer ? "a whole" : "a finite") +
                                       " number belongs");
            }
        }
        for (const auto& c : columns)
            if (c.broken > kShownPerColumn)
                problems.push_back(std::string(table) + ", column " + c.name + ": " +
                                   std::to_string(c.broken - kShownPerColumn) + " more rows like these");
    }
}

bool isJson(const std::string& text) { return nlohmann::json::accept(text); }

}  // namespace

std::vector<std::string> rowProblems(SqlConnection& conn) {
    SqlConnection* db = &conn;
    std::vector<std::string> problems;
    numericCells(conn, problems);
    auto rows = [&](const char* sql, const std::string& what) {
        Statement q(db, sql);
        while (q.step()) problems.push_back(what + " " + q.text(0));
    };
    // Sessions
    rows("SELECT id FROM sessions WHERE kind NOT IN ('arm_training', 'object_teaching', 'image', 'manual', 'test')",
         "session of an unknown kind:");
    rows("SELECT id FROM sessions WHERE ended IS NOT NULL AND ended < started", "session ends before it starts:");
    // JSON is checked here, not in SQL: the two stores' JSON functions differ.
    auto notJson = [&](const char* sql, const std::string& what) {
        Statement q(db, sql);
        while (q.step())
            if (!isJson(q.text(1)) || (q.isNull(2) ? false : !isJson(q.text(2)))) problems.push_back(what + " " + q.text(0));
    };
    notJson("SELECT id, parameters, NULL FROM sessions", "session parameters are not JSON: session");
    rows("SELECT id FROM sessions WHERE frames < 0 OR frame_rate_hz < 0 OR frame_rate_hz > 1000",
         "session with a negative frame count or a frame rate outside 0-1000 Hz:");
    // Snapshots and their features
    // A session's snapshots are numbered on without gaps: from 0, or, when it resumed an interrupted
    // session along its motion, from where that one stopped (hw/session/resume_point.h).
    rows("SELECT session_id FROM snapshots GROUP BY session_id HAVING max(number) - min(number) + 1 <> count(*) OR min(number) < 0",
         "snapshot numbers are not consecutive in session");
    rows("SELECT id FROM snapshots WHERE frame < 0 OR image_width < 0 OR image_height < 0",
         "snapshot with a negative frame or a negative image size:");  // an infinite time: numericCells
    rows("SELECT snapshot_id FROM features GROUP BY snapshot_id HAVING max(ordinal) + 1 <> count(*) OR min(ordinal) <> 0",
         "feature ordinals are not 0..n-1 in snapshot");
    rows("SELECT DISTINCT descriptor_len FROM features WHERE descriptor_len <> 128", "descriptor length is not 128:");
    {
        Statement q(db, "SELECT id, length(descriptor), descriptor_len FROM features WHERE length(descriptor) NOT IN "
                        "(descriptor_len, 4 * descriptor_len)");
        while (q.step())
            problems.push_back("feature " + q.text(0) + ": its descriptor blob is " + q.text(1) + " bytes; its " +
                               q.text(2) + " values take " + q.text(2) + " bytes (uint8) or " +
                               std::to_string(4 * q.integer(2)) + " (float32)");
    }
    rows("SELECT id FROM features WHERE label NOT IN (0, 1, 2)", "feature with an unknown label:");
    rows("SELECT f.id FROM features f JOIN snapshots s ON f.snapshot_id = s.id JOIN sessions se ON s.session_id = "
         "se.id WHERE se.kind IN ('arm_training', 'object_teaching') AND (f.z IS NULL OR f.z <= 0)",
         "stereo feature without a 3D position in front of the camera:");
    rows("SELECT f.id FROM features f JOIN snapshots s ON f.snapshot_id = s.id JOIN sessions se ON s.session_id = "
         "se.id WHERE se.kind = 'arm_training' AND f.label = 1",
         "arm-training feature labelled object:");
    rows("SELECT value FROM meta WHERE key = 'arm_session' AND CAST(value AS INTEGER) NOT IN (SELECT id FROM sessions "
         "WHERE kind = 'arm_training' AND ended IS NOT NULL)",
         "the arm database names a session that is not a complete arm training:");
    rows("SELECT 'missing' WHERE NOT EXISTS (SELECT 1 FROM meta WHERE key = 'revision')", "meta revision is");
    // Rows (id, image blob) whose image does not decode.
    auto undecodable = [&](const char* sql, const std::string& what) {
        Statement q(db, sql);
        while (q.step())
            if (decode(q, 1, cv::IMREAD_UNCHANGED).empty()) problems.push_back(what + " " + q.text(0));
    };
    undecodable("SELECT snapshot_id, jpeg FROM snapshot_images", "snapshot image does not decode: snapshot");
    // RGB-D views: the descriptor blobs hold `keypoints` rows each.
    rows("SELECT id FROM rgbd_views WHERE keypoints <= 0 OR length(gray) <> keypoints * 128 * 4 OR "
         "length(color) <> keypoints * 32 * 4",
         "RGB-D view whose descriptor blobs disagree with its keypoint count: view");
    rows("SELECT id FROM rgbd_views WHERE orientation NOT IN ('radial', 'local')", "RGB-D view of an unknown orientation:");
    undecodable("SELECT id, jpeg FROM rgbd_views WHERE jpeg IS NOT NULL AND length(jpeg) > 0",
                "RGB-D view image does not decode: view");
    // Test images: both images decode, of the recorded size; label masks of that size; classes JSON.
    {
        Statement q(db, "SELECT name, width, height, left_png, right_png FROM test_images");
        while (q.step()) {
            cv::Size size(int(q.integer(1)), int(q.integer(2)));
            cv::Mat left = decode(q, 3, cv::IMREAD_UNCHANGED);
            if (left.empty() || left.size() != size)
                problems.push_back("test image '" + q.text(0) + "': the left image does not decode to its size");
            if (!q.isNull(4)) {
                cv::Mat right = decode(q, 4, cv::IMREAD_UNCHANGED);
                if (right.empty() || right.size() != size)
                    problems.push_back("test image '" + q.text(0) + "': the right image does not decode to its size");
            }
        }
    }
    Statement labels(db, "SELECT t.name, t.width, t.height, l.mask_png, l.classes FROM test_labels l JOIN "
                         "test_images t ON l.image_id = t.id");
    while (labels.step()) {
        cv::Mat m = decode(labels, 3, cv::IMREAD_UNCHANGED);
        if (m.empty() || m.type() != CV_8U || m.cols != labels.integer(1) || m.rows != labels.integer(2))
            problems.push_back("label mask of test image '" + labels.text(0) + "' is not an 8-bit mask of its size");
        const nlohmann::json classes = nlohmann::json::parse(labels.text(4), nullptr, false);
        if (classes.is_discarded()) {
            problems.push_back("label classes of test image '" + labels.text(0) + "' are not JSON");
            continue;
        }
        for (const auto& c : classes)
            if (c.is_object() && c.contains("kind") &&
                !(c["kind"] == "background" || c["kind"] == "arm" || c["kind"] == "object"))
                problems.push_back("label class of an unknown kind in test image " + labels.text(0));
    }
    notJson("SELECT id, parameters, result FROM experiments",
            "experiment whose parameters or result are not JSON: experiment");
    return problems;
}

}  // namespace heft::db
