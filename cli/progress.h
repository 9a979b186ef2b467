// Progress on stderr while a long command runs (check, lab, bench, chart): one line rewritten in
// place, shown only when stderr is a terminal (not "dumb") and --quiet was not given. Scripts,
// pipes and CI see none of it; results always go to stdout.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

namespace facet::cli {

class Progress {
  public:
    explicit Progress(bool quiet) {
        const char* term = std::getenv("TERM");
        on_ = !quiet && isatty(STDERR_FILENO) && !(term && std::strcmp(term, "dumb") == 0);
    }
    ~Progress() { clear(); }
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    bool on() const { return on_; }
    /// Replaces the progress line.
    void show(const std::string& text) {
        if (!on_) return;
        std::cerr << "\r\033[K" << text << std::flush;
        shown_ = true;
    }
    /// Removes the progress line (before results are printed).
    void clear() {
        if (!on_ || !shown_) return;
        std::cerr << "\r\033[K" << std::flush;
        shown_ = false;
    }

  private:
    bool on_ = false, shown_ = false;
};

}  // namespace facet::cli
