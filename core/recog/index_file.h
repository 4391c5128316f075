#pragma once
// The recognizer's FLANN index kept beside its database (issue 17): building the KD-trees over a
// large database costs seconds to minutes, searching it milliseconds, so a user who recognises
// photo after photo builds it once. Two files: DB.flann (FLANN's own format) and DB.flann.json
// (what it was built over: the database's revision, the indexed rows' checksum, the index's
// parameters, and the checksum of DB.flann). An index is used only when every one of those agrees,
// so an edited database, other parameters, or a truncated or altered file mean a rebuild, never a
// wrong answer or a crash inside FLANN. Only regular files are read (a FIFO, a device such as
// /dev/zero or a folder in their place means a rebuild, never a hang). Writes go to temporaries
// (DB.flann.tmp-PID) renamed into place; one left by a process that is gone is removed.
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace cv::flann { class Index; }

namespace heft {

struct IndexFile {
    std::string path;       // DB.flann
    int64_t revision = -1;  // the database's revision when its features were read
    // Another file the recognizer keeps in the same place: beside(".hnsw") is DB.hnsw.
    std::string beside(const std::string& suffix) const;
};

// Beside the database at `databasePath` (`databasePath`.flann); for a PostgreSQL server, in the
// user's cache folder ($XDG_CACHE_HOME/heft or ~/.cache/heft), named by the URI without its password.
IndexFile indexFileBeside(const std::string& databasePath, int64_t revision);

// What an index was built over.
struct IndexKey {
    int64_t revision = -1;
    int rows = 0, cols = 0;
    uint64_t dataChecksum = 0;  // of the indexed descriptors
    int trees = 0;
    uint64_t seed = 0;
};

uint64_t checksumOf(const cv::Mat& continuousData);

// A loaded index is used only when these rows of its data, spread evenly (row i * rows / this),
// find themselves: FLANN's reader accepts some damaged files behind a matching key.
constexpr int kIndexProbeRows = 32;

// The stored index when it was built over `key` and is intact; null otherwise (absent, stale,
// altered): the caller builds it. Never throws for a bad file.
std::unique_ptr<cv::flann::Index> loadIndexFile(const IndexFile& file, const IndexKey& key, const cv::Mat& data);
// Best effort: false (and nothing left behind) when the folder cannot be written.
bool saveIndexFile(cv::flann::Index& index, const IndexFile& file, const IndexKey& key);

}  // namespace heft
