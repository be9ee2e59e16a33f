#pragma once
// Private to isolab::splines_exchange: OCCT's readers run in a forked child process, and what they
// found comes back through a pipe as serialised data.
//
// Why: OCCT 7.6's STEP and IGES transfers dereference null handles when an entity refers to one of
// the wrong type or to none (e.g. StepToGeom::MakeCartesianPoint on a B-spline whose control point
// reference was damaged: SIGSEGV in StepGeom_CartesianPoint::NbCoordinates). Measured on Debian's
// 7.6.3 with 300 randomly mutated copies each of a STEP and an IGES file our writer made: 161 STEP
// and 85 IGES inputs killed the process with SIGSEGV. And one in a few runs of the 40 mutated
// files of test_splines ("mutated files never crash or hang the caller") sends OCCT's STEP parser
// into a loop in StepData_StepReaderData::SetEntityNumbers that outlasted a 30 s limit. A signal is no Standard_Failure,
// so no try block helps (OCC_CATCH_SIGNALS turns SIGSEGV into an exception by longjmp through
// OCCT's frames, which is no safer). In a child, a crash costs the child alone: the caller gets a
// failure naming the file, the phase the reader was in and the signal, and a reader that runs past
// the time limit is killed, so a damaged file can neither crash nor hang the application.
//
// Limits, which is why it can be turned off (ReadOptions::isolate): fork() copies only the calling
// thread, so the child must not wait for a lock another thread of the parent held. The exchange
// lock is held by the caller across the fork; OCCT's read path takes no other process-wide lock
// and starts no threads (TBB is not used by the STEP/IGES transfer). Were that ever to change, the
// child would deadlock and the time limit would end it: a failure, never a hang.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "isolab/splines/Exchange.h"

namespace isolab::splines::detail {

using ReadResult = Result<std::vector<SplineShape>>;

/// Where a reader is, reported when it dies there.
enum class ReadPhase : std::uint8_t { Start, Parse, Transfer, Convert };
const char* phaseText(ReadPhase phase);

/// The reader: calls mark() as it enters each phase.
using ReadFunction = std::function<ReadResult(const std::function<void(ReadPhase)>& mark)>;

/// Runs @p read in a forked child and returns its result; a child that dies (a signal, an abnormal
/// exit) or outlives @p timeoutSeconds becomes a failure at @p where naming @p reader ("OCCT's STEP
/// reader"), the phase and the cause.
ReadResult readIsolated(const std::string& where, const std::string& reader, double timeoutSeconds, const ReadFunction& read);

/// The wire format between child and parent (native byte order: both are one program image).
std::string serialise(const ReadResult& result);
/// nullopt when @p bytes are not one complete serialised result.
std::optional<ReadResult> deserialise(std::string_view bytes);

}  // namespace isolab::splines::detail
