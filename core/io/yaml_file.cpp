#include "core/io/yaml_file.h"

#include "core/error.h"

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

namespace heft {

namespace {

constexpr uintmax_t kMaxYamlBytes = 16u << 20;
constexpr uint64_t kMaxMatrixValues = 1u << 16;  // calibrations and poses hold a few dozen

std::string_view trimRight(std::string_view s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

}  // namespace

void checkYamlStructure(std::string_view text, const std::string& path) {
    std::vector<size_t> indents;  // of the open block mappings and sequences
    bool opensBlock = false;      // the previous line ends in "key:" (or a tag, or "-"): a deeper block may follow
    int flow = 0;                 // open [ and {
    bool seenContent = false;
    uint64_t matrixRows = 0, matrixCols = 0;  // of the opencv-matrix being read
    size_t lineNo = 0;
    for (size_t start = 0; start < text.size();) {
        size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = trimRight(text.substr(start, end - start));
        start = end + 1;
        ++lineNo;
        const std::string where = path + ":" + std::to_string(lineNo) + ": ";
        for (char c : line)
            if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
                throw Error(where + "holds a control character (a stray carriage return?)");
        size_t indent = 0;
        while (indent < line.size() && line[indent] == ' ') ++indent;
        if (indent < line.size() && line[indent] == '\t') throw Error(where + "indented with a tab (YAML indents with spaces)");
        std::string_view content = line.substr(indent);
        if (content.empty() || content[0] == '#') continue;
        if (flow == 0) {
            // OpenCV's parser loops forever on lines like "---L:0", "----" or "--" (fuzzer finds).
            if (content[0] == '%') {
                if (indent != 0 || seenContent) throw Error(where + "a % directive must come first");
                continue;
            }
            if (content.substr(0, 3) == "---" || content.substr(0, 3) == "...") {
                if (indent != 0 || content.size() != 3)
                    throw Error(where + "a document marker is '---' or '...' alone on its line");
                indents.clear(), opensBlock = false;
                continue;
            }
            if (content[0] == '-' && content.size() > 1 && content[1] != ' ')
                throw Error(where + "a sequence entry is '- value' (a dash and a space)");
            seenContent = true;
            if (indents.empty()) {
                if (indent != 0) throw Error(where + "the first entry is indented");
                indents.push_back(0);
            } else if (indent > indents.back()) {
                if (!opensBlock) throw Error(where + "indented deeper than the entry above it, which holds a value");
                indents.push_back(indent);
            } else {
                while (!indents.empty() && indents.back() > indent) indents.pop_back();
                if (indents.empty() || indents.back() != indent)
                    throw Error(where + "its indentation matches no enclosing entry");
            }
        }
        char quote = 0;
        size_t cut = content.size();
        for (size_t k = 0; k < content.size(); ++k) {
            char c = content[k];
            if (quote) {
                if (c == '\\' && quote == '"') ++k;
                else if (c == quote) quote = 0;
                continue;
            }
            if (c == '"' || c == '\'') {
                // A quote opens a string at the start of a value, not inside a word (it's).
                if (k == 0 || content[k - 1] == ' ' || content[k - 1] == '[' || content[k - 1] == '{' ||
                    content[k - 1] == ',' || content[k - 1] == ':')
                    quote = c;
            } else if (c == '#' && (k == 0 || content[k - 1] == ' ')) {
                cut = k;
                break;
            } else if (c == '[' || c == '{') {
                ++flow;
            } else if (c == ']' || c == '}') {
                if (--flow < 0) throw Error(where + "a '" + std::string(1, c) + "' closes nothing");
            }
        }
        if (quote) throw Error(where + "a quoted text is not closed on its line");
        // OpenCV allocates a matrix's rows x cols before it reads the data: bound it first.
        if (content.find("!!opencv-matrix") != std::string_view::npos) matrixRows = matrixCols = 0;
        for (auto [key, slot] : {std::pair{std::string_view("rows:"), &matrixRows}, {std::string_view("cols:"), &matrixCols}})
            if (content.substr(0, key.size()) == key) {
                std::string_view v = trimRight(content.substr(key.size()));
                while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
                uint64_t n = 0;
                auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
                *slot = ec == std::errc() && p == v.data() + v.size() ? n : 0;
                if (ec == std::errc::result_out_of_range || matrixRows * matrixCols > kMaxMatrixValues)
                    throw Error(where + "a matrix of more than " + std::to_string(kMaxMatrixValues) +
                                " values is larger than any Heft reads");
            }
        std::string_view value = trimRight(content.substr(0, cut));
        opensBlock = flow == 0 && !value.empty() &&
                     (value.back() == ':' || value == "-" || value.rfind("- ", 0) == 0 ||
                      value.find(": !!") != std::string_view::npos || value.rfind("!!", 0) == 0);
    }
    if (flow > 0) throw Error(path + ": a '[' or '{' is never closed");
}

cv::FileStorage openYamlFile(const std::string& path, const std::string& what) {
    std::error_code ec;
    auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) throw Error(path + ": no such " + what);
    if (!std::filesystem::is_regular_file(st)) throw Error(path + ": is not a regular file (a folder or a device?)");
    auto size = std::filesystem::file_size(path, ec);
    if (ec || size > kMaxYamlBytes) throw Error(path + ": too large for a " + what + " (over 16 MiB)");
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    if (!in.good() && !in.eof()) throw Error(path + ": cannot be read");
    size_t first = text.find_first_not_of(" \t\r\n");
    bool xmlOrJson = first != std::string::npos && (text[first] == '<' || text[first] == '{');
    if (!xmlOrJson) checkYamlStructure(text, path);
    cv::FileStorage f;
    try {
        // Parsed from the bytes checked above, not from the file again.
        f.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | (xmlOrJson ? 0 : cv::FileStorage::FORMAT_YAML));
    } catch (const cv::Exception& e) {
        throw Error(path + ": not a readable " + what + " (" + e.err + ")");
    } catch (const std::exception& e) {
        throw Error(path + ": not a readable " + what + " (" + e.what() + ")");
    }
    if (!f.isOpened()) throw Error(path + ": not a readable " + what);
    return f;
}

}  // namespace heft
