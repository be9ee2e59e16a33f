// STEP and IGES files through OCCT's XCAF readers and writers (Exchange.h). Every OCCT call here
// runs under detail::exchangeMutex() (OCCT's exchange settings are process-wide) and inside a try
// block: no Standard_Failure leaves this file.
#include "isolab/splines/Exchange.h"

#include <array>
#include <fstream>
#include <functional>
#include <string_view>

#include <IGESCAFControl_Reader.hxx>
#include <IGESCAFControl_Writer.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESData_IGESModel.hxx>
#include <IGESData_IGESWriter.hxx>
#include <IGESSelect_WorkLibrary.hxx>
#include <Interface_FloatWriter.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Controller.hxx>

#include "OcctConvert.h"
#include "ReadIsolation.h"
#include "XcafShapes.h"
#include "isolab/geom/AtomicFile.h"

namespace isolab::splines {

namespace fs = std::filesystem;
using detail::failureText;

namespace {

enum class Format { Step, Iges };

const char* formatName(Format format) { return format == Format::Step ? "STEP" : "IGES"; }

/// The first and the last few kilobytes of a file, enough to tell its kind and whether it ends.
struct FileEnds {
    std::uintmax_t size = 0;
    std::string head, tail;
};

Result<FileEnds> readEnds(const fs::path& path) {
    const std::string where = path.string();
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) return Result<FileEnds>::failure("file does not exist", where);
    if (!fs::is_regular_file(status)) return Result<FileEnds>::failure("not a regular file", where);
    FileEnds ends;
    ends.size = fs::file_size(path, ec);
    if (ec) return Result<FileEnds>::failure("cannot read the file size: " + ec.message(), where);
    if (ends.size == 0) return Result<FileEnds>::failure("file is empty", where);
    std::ifstream in(path, std::ios::binary);
    if (!in) return Result<FileEnds>::failure("cannot open the file", where);
    constexpr std::uintmax_t kEnd = 4096;
    ends.head.resize(static_cast<std::size_t>(std::min(ends.size, kEnd)));
    in.read(ends.head.data(), static_cast<std::streamsize>(ends.head.size()));
    const std::uintmax_t tailStart = ends.size > kEnd ? ends.size - kEnd : 0;
    in.seekg(static_cast<std::streamoff>(tailStart));
    ends.tail.resize(static_cast<std::size_t>(ends.size - tailStart));
    in.read(ends.tail.data(), static_cast<std::streamsize>(ends.tail.size()));
    if (!in) return Result<FileEnds>::failure("cannot read the file", where);
    return ends;
}

std::string_view trimmedStart(std::string_view s) {
    if (s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);  // a UTF-8 byte order mark
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r' || s.front() == '\n')) s.remove_prefix(1);
    return s;
}

/// The section letter (column 73) of an IGES line, 0 when the line is shorter.
char igesSection(std::string_view line) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line.size() >= 73 ? line[72] : '\0';
}

/// Tells a file of the wrong kind, or one cut short, before OCCT's parser sees it: OCCT reads what
/// it can of a truncated file and calls it done.
Status checkSignature(const FileEnds& ends, Format format, const std::string& where) {
    if (format == Format::Step) {
        if (trimmedStart(ends.head).substr(0, 13) != "ISO-10303-21;")
            return Status::failure("not a STEP file (it does not begin with ISO-10303-21;)", where);
        if (ends.tail.find("END-ISO-10303-21") == std::string::npos)
            return Status::failure("truncated STEP file (no END-ISO-10303-21; at its end)", where);
        return Ok{};
    }
    const std::string_view head(ends.head);
    const char first = igesSection(head.substr(0, head.find('\n')));
    if (first != 'S' && first != 'G')
        return Status::failure("not an IGES file (its first line is not an 80-column start or global section line)", where);
    std::string_view tail(ends.tail);
    while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r' || tail.back() == ' ' || tail.back() == '\0')) tail.remove_suffix(1);
    const std::size_t lastLine = tail.rfind('\n');
    if (igesSection(tail.substr(lastLine == std::string_view::npos ? 0 : lastLine + 1)) != 'T')
        return Status::failure("truncated IGES file (its last line is not the terminate section)", where);
    return Ok{};
}

const char* readStatusText(IFSelect_ReturnStatus status) {
    switch (status) {
        case IFSelect_RetVoid: return "it holds no entities";
        case IFSelect_RetError: return "syntax error";
        case IFSelect_RetFail: return "the file cannot be read";
        case IFSelect_RetStop: return "the reader stopped";
        case IFSelect_RetDone: break;
    }
    return "unknown reader status";
}

/// OCCT's exchange settings live in Interface_Static, defined when a controller is initialised.
void initControllers() {
    STEPControl_Controller::Init();
    IGESControl_Controller::Init();
}

/// IGESControl_Writer::Write with STEP's precision: OCCT's IGES writer prints reals with 10
/// significant digits ("%.9E", 1.2e-5 mm at 10^5 mm); STEP's 13 ("%.12E") keep a round trip within
/// 1e-12 relative. (OCCT's float writer garbles longer forms: "%.16E" of 1e-20 comes out as
/// "9.9999999999999", its exponent cut off.)
bool printIges(IGESControl_Writer& writer, const std::string& path) {
    writer.ComputeModel();
    if (writer.Model()->NbEntities() == 0) return false;
    IGESData_IGESWriter printer(writer.Model());
    Interface_FloatWriter& reals = printer.FloatWriter();
    reals.SetFormat("%.12E");
    reals.SetFormatForRange("%.12f", 0.1, 1000.);
    reals.SetZeroSuppress(Standard_True);
    printer.SendModel(IGESSelect_WorkLibrary::DefineProtocol());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    return out && printer.Print(out) && out.flush();
}

/// The reader run inside the isolation (ReadIsolation.h): parses, transfers and converts.
Result<std::vector<SplineShape>> readWithOcct(const fs::path& path, Format format, const std::function<void(detail::ReadPhase)>& mark) {
    using R = Result<std::vector<SplineShape>>;
    const std::string where = path.string();
    try {
        initControllers();
        // Shapes arrive in millimetres whatever the file's unit (STEP's SI_UNIT, IGES's global
        // section), and IGES B-splines as they are: OCCT's default (1) removes knots to reach C1.
        Interface_Static::SetCVal("xstep.cascade.unit", "MM");
        Interface_Static::SetIVal("read.iges.bspline.continuity", 0);
        detail::XcafDocument document;
        IFSelect_ReturnStatus status = IFSelect_RetVoid;
        mark(detail::ReadPhase::Parse);
        bool transferred = false;
        if (format == Format::Step) {
            STEPCAFControl_Reader reader;
            reader.SetNameMode(Standard_True);
            status = reader.ReadFile(path.c_str());
            mark(detail::ReadPhase::Transfer);
            if (status == IFSelect_RetDone) transferred = reader.Transfer(document.get());
        } else {
            IGESCAFControl_Reader reader;
            reader.SetNameMode(Standard_True);
            status = reader.ReadFile(path.c_str());
            mark(detail::ReadPhase::Transfer);
            if (status == IFSelect_RetDone) transferred = reader.Transfer(document.get());
        }
        if (status != IFSelect_RetDone)
            return R::failure(std::string("not a valid ") + formatName(format) + " file: " + readStatusText(status), where);
        if (!transferred) return R::failure("no curve or surface in the file (OCCT transferred no shape)", where);
        mark(detail::ReadPhase::Convert);
        auto shapes = detail::shapesFromDocument(document, where);
        if (shapes->empty()) {
            std::string message = "no curve or surface in the file";
            for (const Diagnostic& d : shapes.diagnostics()) message += "; " + d.message;
            return R::failure(message, where);
        }
        return shapes;
    } catch (const Standard_Failure& failure) {
        return R::failure(std::string("OCCT failed reading the ") + formatName(format) + " file: " + failureText(failure), where);
    } catch (const std::exception& e) {
        return R::failure(std::string("reading failed: ") + e.what(), where);
    }
}

Result<std::vector<SplineShape>> readFile(const fs::path& path, Format format, const ReadOptions& options) {
    using R = Result<std::vector<SplineShape>>;
    const std::string where = path.string();
    const auto ends = readEnds(path);
    if (!ends) return R::failureFrom(ends);
    if (Status signature = checkSignature(*ends, format, where); !signature) return R::failureFrom(signature);
    std::lock_guard lock(detail::exchangeMutex());
    detail::silenceOcctMessages();
    const auto read = [&](const std::function<void(detail::ReadPhase)>& mark) { return readWithOcct(path, format, mark); };
    if (!options.isolate) return read([](detail::ReadPhase) {});
    return detail::readIsolated(where, std::string("OCCT's ") + formatName(format) + " reader", options.timeoutSeconds, read);
}

Status writeFile(const std::vector<SplineShape>& shapes, const fs::path& path, Format format) {
    const std::string where = path.string();
    if (shapes.empty()) return Status::failure("nothing to write (no shapes)", where);
    for (std::size_t i = 0; i < shapes.size(); ++i) {
        const SplineShape& s = shapes[i];
        const std::string location = where + ": shape " + std::to_string(i) + (s.name.empty() ? "" : " '" + s.name + "'");
        Status valid = s.isCurve() ? geom::checkNurbsCurve(s.curve(), location) : geom::checkNurbsSurface(s.surface(), location);
        if (!valid) return valid;
    }
    std::lock_guard lock(detail::exchangeMutex());
    detail::silenceOcctMessages();
    try {
        initControllers();
        detail::XcafDocument document;
        if (Status added = detail::addShapes(document, shapes); !added) {
            const Diagnostic& d = added.diagnostics().front();
            return Status::failure(d.message, where + ": " + d.location);
        }
        AtomicFile file(path);
        if (Status opened = file.open(); !opened) return opened;
        // OCCT writes the temporary file itself (by name); AtomicFile syncs and renames it.
        const std::string temporary = file.temporaryPath().string();
        bool written = false;
        if (format == Format::Step) {
            Interface_Static::SetCVal("write.step.unit", "MM");
            Interface_Static::SetCVal("write.step.schema", "AP214IS");
            STEPCAFControl_Writer writer;
            writer.SetNameMode(Standard_True);
            written = writer.Transfer(document.get(), STEPControl_AsIs) && writer.Write(temporary.c_str()) == IFSelect_RetDone;
        } else {
            Interface_Static::SetCVal("write.iges.unit", "MM");
            Interface_Static::SetIVal("write.iges.brep.mode", 0);  // faces as trimmed surfaces (144 on 128)
            IGESCAFControl_Writer writer;  // reads the unit and the mode when constructed
            writer.SetNameMode(Standard_True);
            written = writer.Transfer(document.get()) && printIges(writer, temporary);
        }
        if (!written) return Status::failure(std::string("OCCT could not write the ") + formatName(format) + " file", where);
        return file.commit();
    } catch (const Standard_Failure& failure) {
        return Status::failure(std::string("OCCT failed writing the ") + formatName(format) + " file: " + failureText(failure), where);
    } catch (const std::exception& e) {
        return Status::failure(std::string("writing failed: ") + e.what(), where);
    }
}

}  // namespace

Status writeStep(const std::vector<SplineShape>& shapes, const fs::path& path) { return writeFile(shapes, path, Format::Step); }
Status writeIges(const std::vector<SplineShape>& shapes, const fs::path& path) { return writeFile(shapes, path, Format::Iges); }
Result<std::vector<SplineShape>> readStep(const fs::path& path, const ReadOptions& options) {
    return readFile(path, Format::Step, options);
}
Result<std::vector<SplineShape>> readIges(const fs::path& path, const ReadOptions& options) {
    return readFile(path, Format::Iges, options);
}

}  // namespace isolab::splines
