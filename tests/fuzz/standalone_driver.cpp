// The fuzz driver for compilers without libFuzzer (GCC): the same command line as libFuzzer
// (-max_total_time=S, -runs=N, -seed=N, -timeout=S, -max_len=N, -rss_limit_mb=N, then corpus
// folders or files). Every corpus input runs once (the regressions), then random mutations of
// them (bit flips, interesting numbers in text and binary, cuts, duplications, splices) run until
// the time or the run count is spent. A crash or a timeout writes the input that caused it to
// ./crash-<hash> (or $HEFT_FUZZ_ARTIFACTS/) before the process dies.
#include "fuzz_target.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <random>
#include <vector>

namespace {

std::vector<uint8_t> current;  // the input being run, for the crash handler

void saveCurrent(const char* kind) {
    const char* dir = std::getenv("HEFT_FUZZ_ARTIFACTS");
    std::string path = std::string(dir ? dir : ".") + "/" + kind + "-" + std::to_string(std::hash<std::string>()(
                                                                        std::string(current.begin(), current.end())));
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(current.data(), 1, current.size(), f);
        std::fclose(f);
        std::fprintf(stderr, "\n==fuzz== input written to %s (%zu bytes)\n", path.c_str(), current.size());
    }
}

void onCrash(int sig) {
    saveCurrent("crash");
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

void onTimeout(int) {
    std::fprintf(stderr, "\n==fuzz== an input ran past -timeout\n");
    saveCurrent("timeout");
    std::_Exit(70);
}

bool isDigit(uint8_t c) { return c >= '0' && c <= '9'; }

void mutate(std::vector<uint8_t>& d, const std::vector<std::vector<uint8_t>>& corpus, std::mt19937_64& rng, size_t maxLen) {
    auto pick = [&](size_t n) { return n ? size_t(rng() % n) : 0; };
    static const char* numbers[] = {"0", "-1", "1", "-4", "4294967295", "2147483648", "1e999", "nan", "-0", "65536",
                                    "99999999999", "0.0001", "inf", "3"};
    int steps = 1 + int(rng() % 6);
    for (int s = 0; s < steps; ++s) {
        switch (rng() % 9) {
        case 0:  // flip a bit
            if (!d.empty()) d[pick(d.size())] ^= uint8_t(1u << (rng() % 8));
            break;
        case 1:  // an interesting byte
            if (!d.empty()) d[pick(d.size())] = uint8_t(std::vector<int>{0, 0xff, 0x7f, 0x80, '\n', ' ', '[', ']', '"', '-'}[rng() % 10]);
            break;
        case 2: {  // an interesting 32-bit value
            if (d.size() < 4) break;
            uint32_t v = std::vector<uint32_t>{0, 1, 0xffffffffu, 0x7fffffffu, 0x80000000u, 0x10000u}[rng() % 6];
            std::memcpy(&d[pick(d.size() - 3)], &v, 4);
            break;
        }
        case 3: {  // a number in text replaced by an interesting one
            if (d.empty()) break;
            size_t at = pick(d.size()), tries = 0;
            while (!isDigit(d[at]) && tries++ < 64) at = (at + 1) % d.size();
            if (!isDigit(d[at])) break;
            size_t b = at, e = at;
            while (b > 0 && (isDigit(d[b - 1]) || d[b - 1] == '.' || d[b - 1] == '-')) --b;
            while (e < d.size() && (isDigit(d[e]) || d[e] == '.' || d[e] == 'e')) ++e;
            const char* n = numbers[rng() % (sizeof numbers / sizeof *numbers)];
            d.erase(d.begin() + long(b), d.begin() + long(e));
            d.insert(d.begin() + long(b), n, n + std::strlen(n));
            break;
        }
        case 4:  // cut the end
            if (!d.empty()) d.resize(pick(d.size()));
            break;
        case 5: {  // erase a range
            if (d.empty()) break;
            size_t a = pick(d.size()), n = 1 + pick(std::min<size_t>(d.size() - a, 64));
            d.erase(d.begin() + long(a), d.begin() + long(a + n));
            break;
        }
        case 6: {  // duplicate a range
            if (d.empty()) break;
            size_t a = pick(d.size()), n = 1 + pick(std::min<size_t>(d.size() - a, 64));
            std::vector<uint8_t> part(d.begin() + long(a), d.begin() + long(a + n));
            d.insert(d.begin() + long(pick(d.size())), part.begin(), part.end());
            break;
        }
        case 7: {  // splice in part of another input
            const auto& o = corpus[pick(corpus.size())];
            if (o.empty()) break;
            size_t a = pick(o.size()), n = 1 + pick(std::min<size_t>(o.size() - a, 256));
            d.insert(d.begin() + long(pick(d.size() + 1)), o.begin() + long(a), o.begin() + long(a + n));
            break;
        }
        case 8:  // insert random bytes
            for (size_t k = 0, n = 1 + pick(8); k < n; ++k) d.insert(d.begin() + long(pick(d.size() + 1)), uint8_t(rng()));
            break;
        }
    }
    if (d.size() > maxLen) d.resize(maxLen);
}

bool readFile(const std::filesystem::path& p, std::vector<uint8_t>& out) {
    std::ifstream in(p, std::ios::binary);
    if (!in) return false;
    out.assign(std::istreambuf_iterator<char>(in), {});
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    double maxTime = 0;
    long long runs = -1;
    unsigned long long seed = std::random_device{}();
    unsigned timeout = 20;
    size_t maxLen = 4 << 20;
    long rssLimit = 4096;
    std::vector<std::vector<uint8_t>> corpus;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&](const char* flag) { return a.substr(std::strlen(flag)); };
        if (a.rfind("-max_total_time=", 0) == 0) maxTime = std::stod(value("-max_total_time="));
        else if (a.rfind("-runs=", 0) == 0) runs = std::stoll(value("-runs="));
        else if (a.rfind("-seed=", 0) == 0) seed = std::stoull(value("-seed="));
        else if (a.rfind("-timeout=", 0) == 0) timeout = unsigned(std::stoul(value("-timeout=")));
        else if (a.rfind("-max_len=", 0) == 0) maxLen = std::stoul(value("-max_len="));
        else if (a.rfind("-rss_limit_mb=", 0) == 0) rssLimit = std::stol(value("-rss_limit_mb="));
        else if (a.rfind("-", 0) == 0) std::fprintf(stderr, "ignoring %s\n", a.c_str());
        else if (std::filesystem::is_directory(a)) {
            std::vector<std::filesystem::path> files;
            for (const auto& e : std::filesystem::directory_iterator(a))
                if (e.is_regular_file()) files.push_back(e.path());
            std::sort(files.begin(), files.end());
            for (const auto& f : files) {
                corpus.emplace_back();
                if (!readFile(f, corpus.back()) || corpus.back().size() > maxLen) corpus.pop_back();
            }
        } else if (std::filesystem::is_regular_file(a)) {
            corpus.emplace_back();
            readFile(a, corpus.back());
        } else {
            std::fprintf(stderr, "no such corpus: %s (skipped)\n", a.c_str());
        }
    }
    for (int s : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL}) std::signal(s, onCrash);
    std::signal(SIGALRM, onTimeout);
#if !defined(__SANITIZE_ADDRESS__)
    rlimit as{rlim_t(rssLimit) << 20, rlim_t(rssLimit) << 20};  // a runaway allocation throws bad_alloc
    setrlimit(RLIMIT_AS, &as);
#endif
    if (corpus.empty()) corpus.emplace_back();
    auto run = [&](const std::vector<uint8_t>& input) {
        current = input;
        alarm(timeout);
        LLVMFuzzerTestOneInput(current.data(), current.size());
        alarm(0);
    };
    long long executed = 0;
    for (const auto& c : corpus) run(c), ++executed;
    std::mt19937_64 rng(seed);
    auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    while ((runs < 0 ? maxTime > 0 : executed < runs) && (maxTime <= 0 || elapsed() < maxTime)) {
        std::vector<uint8_t> input = corpus[size_t(rng() % corpus.size())];
        mutate(input, corpus, rng, maxLen);
        run(input);
        ++executed;
    }
    std::printf("==fuzz== done: %lld executions in %.1f s (%zu corpus inputs, seed %llu), no crash\n", executed, elapsed(),
                corpus.size(), seed);
    return 0;
}
