#pragma once
// The shape of a FLANN KD-tree index file (OpenCV 4.6's FLANN 1.6.10, as cv::flann::Index::save
// writes it), checked before FLANN reads one. FLANN's reader trusts every count and pointer in
// the file: a tree count allocates that many roots (gigabytes from 4 bytes), a non-null child
// recurses (without end on garbage, and deep enough to exhaust the stack), and a tree cut short
// loads "successfully" and asserts in the first search. A file that passes this check is exactly
// what FLANN's reader reads to its end and nothing else.
#include <string>

namespace heft {

// "" when `path` holds the header for `rows` x `cols` float data with L2 distance and `trees`
// randomised KD-trees, each a binary tree whose leaves hold every row once, and nothing after
// them; otherwise what is wrong. Reads the file once, never more than the file holds.
std::string kdTreeFileProblem(const std::string& path, int rows, int cols, int trees);

}  // namespace heft
