#include "facet/program.h"

#include <set>

#include "facet/parser.h"

namespace facet {

const char* inputName(Input i) {
    static const char* names[] = {"N",   "L",   "V",   "T",   "B",   "H",   "R",   "NoL", "NoV",
                                  "NoH", "LoH", "VoH", "VoR", "LoV", "LoT", "VoT", "HoT", "HoB"};
    return names[static_cast<int>(i)];
}

bool inputIsVector(Input i) {
    return i <= Input::R;
}

bool Program::isStdlib(const SourceFile* file) const {
    for (const auto& m : modules)
        if (m->file == file) return m->is_stdlib;
    return false;
}

namespace {

std::string dirOf(const std::string& path) {
    size_t s = path.rfind('/');
    return s == std::string::npos ? std::string() : path.substr(0, s + 1);
}

// Collapses "a/./b" and "a/x/../b" so that one file imported by two spellings is loaded once.
std::string normalizePath(const std::string& path) {
    std::vector<std::string> parts;
    bool absolute = !path.empty() && path[0] == '/';
    size_t i = 0;
    while (i <= path.size()) {
        size_t j = path.find('/', i);
        if (j == std::string::npos) j = path.size();
        std::string part = path.substr(i, j - i);
        if (part == "..") {
            if (!parts.empty() && parts.back() != "..")
                parts.pop_back();
            else if (!absolute)
                parts.push_back(part);
        } else if (!part.empty() && part != ".") {
            parts.push_back(part);
        }
        i = j + 1;
    }
    std::string out = absolute ? "/" : "";
    for (size_t k = 0; k < parts.size(); ++k) out += (k ? "/" : "") + parts[k];
    return out.empty() ? "." : out;
}

class Loader {
  public:
    explicit Loader(Program& p) : p_(p) {}

    void stdlib() {
        for (const auto& [name, text] : stdlibSources()) {
            auto& file =
                p_.files.emplace_back(std::make_unique<SourceFile>("<stdlib>/" + name, text));
            addModule(*file, true);
        }
    }

    void path(const std::string& raw, const Loc& from) {
        std::string path = normalizePath(raw);
        for (const std::string& s : stack_)
            if (s == path) {
                std::string chain;
                for (const std::string& c : stack_) chain += c + " -> ";
                throw CompileError(from, "cyclic import: " + chain + path);
            }
        if (done_.count(path)) return;
        std::string text = readFile(path, from);
        auto& file = p_.files.emplace_back(std::make_unique<SourceFile>(path, std::move(text)));
        if (from.file) importer_.emplace(path, from);
        stack_.push_back(path);
        Module& m = addModule(*file, false);
        for (const ImportDecl& imp : m.imports) {
            std::string target =
                imp.path.empty() || imp.path[0] == '/' ? imp.path : dirOf(path) + imp.path;
            this->path(target, imp.loc);
        }
        stack_.pop_back();
        done_.insert(path);
    }

    void text(const std::string& path, const std::string& text) {
        auto& file = p_.files.emplace_back(std::make_unique<SourceFile>(path, text));
        Module& m = addModule(*file, false);
        if (!m.imports.empty())
            throw CompileError(m.imports[0].loc,
                               "imports are not available for text given in memory");
    }

    /// Where the file of an error was imported from, up to the file given on the command line:
    /// one "note:" line per import, innermost first ("" for a file not imported).
    std::string importChain(const Loc& at) const {
        std::string out;
        if (!at.file) return out;
        std::string file = at.file->path;
        for (int depth = 0; depth < 64; ++depth) {
            auto it = importer_.find(file);
            if (it == importer_.end()) break;
            const Loc& from = it->second;
            out += "\n" + from.file->path + ":" + std::to_string(from.line) + ":" +
                   std::to_string(from.col) + ": note: " + file + " is imported here";
            file = from.file->path;
        }
        return out;
    }

  private:
    Module& addModule(const SourceFile& file, bool is_stdlib) {
        auto m = std::make_unique<Module>(parse(file));
        m->is_stdlib = is_stdlib;
        Module& ref = *m;
        p_.modules.push_back(std::move(m));
        for (auto& t : ref.terms)
            declare(t->name, t->loc), p_.terms[t->name] = t.get(), p_.term_order.push_back(t.get());
        for (auto& d : ref.models)
            declare(d->name, d->loc), p_.models[d->name] = d.get(),
                                      p_.model_order.push_back(d.get());
        for (auto& d : ref.materials)
            declare(d->name, d->loc), p_.materials[d->name] = d.get(),
                                      p_.material_order.push_back(d.get());
        for (auto& d : ref.scenes)
            declare(d->name, d->loc), p_.scenes[d->name] = d.get(),
                                      p_.scene_order.push_back(d.get());
        return ref;
    }

    void declare(const std::string& name, const Loc& loc) {
        auto it = first_.find(name);
        if (it != first_.end()) {
            const Loc& f = it->second;
            throw CompileError(loc, "duplicate definition of '" + name + "': first defined at " +
                                        f.file->path + ":" + std::to_string(f.line) + ":" +
                                        std::to_string(f.col));
        }
        first_[name] = loc;
    }

    Program& p_;
    std::vector<std::string> stack_;
    std::set<std::string> done_;
    std::map<std::string, Loc> first_;
    std::map<std::string, Loc> importer_;  // a file's path -> the import that first loaded it
};

/// The error loadProgram throws: a CompileError that owns the failed program, so that the
/// SourceFile its loc() points at lives as long as the exception (caught by reference).
/// Its text ends with the import chain of the error's file (Loader::importChain).
class LoadError : public CompileError {
  public:
    LoadError(const CompileError& e, std::unique_ptr<Program> p, std::string chain)
        : CompileError(e), program_(std::move(p)), text_(std::string(e.what()) + chain) {}
    const char* what() const noexcept override { return text_.c_str(); }

  private:
    std::shared_ptr<const Program> program_;
    std::string text_;
};

}  // namespace

std::unique_ptr<Program> loadProgram(const std::vector<std::string>& paths) {
    auto p = std::make_unique<Program>();
    Loader l(*p);
    try {
        l.stdlib();
        for (const std::string& path : paths) l.path(path, Loc{});
        typeCheck(*p);
    } catch (const CompileError& e) {
        throw LoadError(e, std::move(p), l.importChain(e.loc()));
    }
    return p;
}

std::unique_ptr<Program> loadProgramFromText(const std::string& path, const std::string& text) {
    auto p = std::make_unique<Program>();
    Loader l(*p);
    try {
        l.stdlib();
        l.text(path, text);
        typeCheck(*p);
    } catch (const CompileError& e) {
        throw LoadError(e, std::move(p), "");
    }
    return p;
}

}  // namespace facet
