#pragma once
// Private helpers for the text-based readers and writers of src/io (not installed).
#include <string>
#include <string_view>
#include <vector>

namespace vantage::io::detail {

/// Whole file as bytes; throws kIo "<path>: cannot open <what>" when it cannot be read.
std::string read_file_bytes(const std::string& path, std::string_view what = "for reading");

/// 1-based line number of byte `offset` in `text` (for parser errors that report offsets).
long line_of_offset(std::string_view text, std::size_t offset);

/// Drops a UTF-8 byte-order mark, which Windows tools put before CSV and XML.
std::string_view strip_bom(std::string_view text);

std::string_view trim(std::string_view s);
std::string to_lower(std::string_view s);

/// Splits on `sep`, keeping empty fields.
std::vector<std::string_view> split(std::string_view s, char sep);
/// Splits on runs of blanks (space, tab, CR, LF).
std::vector<std::string_view> split_blanks(std::string_view s);

/// Locale-independent number parsing of a whole field ("nan" accepted); false on junk.
bool parse_number(std::string_view field, double& value);

/// Shortest text that reads back to the same double (fmt's `{}`: fixed notation from 1e-4 up
/// to 1e16, else exponent); "nan" for NaN, "inf" / "-inf" for infinities.
std::string format_number(double value);

/// Lines of `text` without their terminators ('\n', "\r\n").
std::vector<std::string_view> lines_of(std::string_view text);

}  // namespace vantage::io::detail
