#pragma once
/// Streaming reads of large JSON files (a program of a million waypoints):
/// the elements of the top-level object's arrays are handed over one at a
/// time as they are parsed and dropped, with every check of
/// load_json_file (json_reader.hpp): size bound, depth limit, duplicate keys,
/// numbers a double holds, file and line in errors.

#include <functional>
#include <string>

#include "vdt/core/json_reader.hpp"

namespace vdt {

/// Receives, while a file is parsed, each element of an array that is a
/// field of the top-level object: the field's key, the element's index, the
/// element and the line it ends on. Returns true when it took the element,
/// which is then dropped from the document (so a long array is never held
/// whole); false keeps it.
using ArrayElementSink =
    std::function<bool(const std::string& key, size_t index, const Json& element, int line)>;

/// load_json_file with every check, handing the elements of the top-level
/// object's array fields to `sink` as they are parsed (see ArrayElementSink).
/// An exception from the sink propagates unchanged.
Json load_json_file_streaming(const std::string& path, const ArrayElementSink& sink,
                              size_t max_bytes = kMaxJsonFileBytes);

/// parse_json with every check, handing the elements of the top-level
/// object's array fields to `sink` as they are parsed (as load_json_file_streaming).
Json parse_json_streaming(const std::string& text, const InputLocation& where,
                          const ArrayElementSink& sink);

}  // namespace vdt
