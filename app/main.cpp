// heft: one executable, a table of named commands. `heft` or `heft gui` opens the window;
// `heft <command>` runs headless and needs no display.
#include "app/command_args.h"
#include "app/commands.h"
#include "app/version.h"
#include "core/error.h"

#include <opencv2/core/utility.hpp>

#include <cstring>
#include <iostream>

namespace {

void usage(std::ostream& out) {
    out << "Heft " << heft::app::versionString() << ": teach a robot to recognise objects by manipulating them.\n\n"
        << "usage: heft [command] [options]   (no command: the GUI)\n\ncommands:\n";
    for (const auto& c : heft::app::commands()) {
        std::string name = c.name;
        out << "  " << name << std::string(name.size() < 18 ? 18 - name.size() : 1, ' ') << c.summary << '\n'
            << "      heft " << name << ' ' << c.usage << '\n';
    }
    out << "\n  Commands that run a pipeline (all but gui, db, calibrate and paths) also take\n      "
        << heft::app::pipelineUsage() << "\n  `heft params` lists the parameters, with their units and allowed values.\n"
        << "  heft <command> --help shows a command's options. heft --version shows the build.\n";
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) return heft::app::runGui(argc, argv);
    std::string cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
        usage(std::cout);
        return 0;
    }
    if (cmd == "--version") {
        std::cout << heft::app::versionReport();
        return 0;
    }
    for (const auto& c : heft::app::commands()) {
        if (cmd != c.name) continue;
        for (int i = 2; i < argc; ++i)
            if (!std::strcmp(argv[i], "--help")) {
                std::cout << "usage: heft " << c.name << ' ' << c.usage << "\n\n" << c.summary << '\n';
                if (c.pipeline)
                    std::cout << "\npipeline options: " << heft::app::pipelineUsage()
                              << "\n  (`heft params` lists every parameter, its unit and allowed values)\n";
                return 0;
            }
        try {
            return c.run(argc - 1, argv + 1);
        } catch (const heft::Error& e) {
            std::cerr << "heft " << c.name << ": error: " << e.what() << '\n';
            return 2;
        } catch (const cv::Exception& e) {
            std::cerr << "heft " << c.name << ": error (OpenCV): " << e.what() << '\n';
            return 2;
        } catch (const std::exception& e) {
            std::cerr << "heft " << c.name << ": error: " << e.what() << '\n';
            return 2;
        }
    }
    std::cerr << "heft: unknown command '" << cmd << "'\n\n";
    usage(std::cerr);
    return 2;
}
