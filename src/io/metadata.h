// Record metadata by key, as files (`# load_N: 0.45`) and the CLI (`--load-N 0.45`) give it. One
// table of keys (MetadataKeys) says each key's unit, where it sets the record and what it means;
// it drives SetMetadata, MetadataJson, the record file's /metadata group (hdf5_record.cpp),
// the CSV header keys, binary files' properties (formats/binary_common.h), `roughvib import`'s
// flags and the table in data_schema/record.md. To add a key: add a field to the record
// (record.h), a row to kKeys in metadata.cpp, its object to data_schema/record.layout.json, and
// regenerate the docs table (MetadataKeysMarkdown).
#pragma once
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/record.h"
#include "io/units.h"

namespace roughvib::io {

// What a key's value must be.
enum class MetadataRule {
  kPositive,  // a finite number > 0 (the campaign manifest's rule, Above(0))
  kNonzero,   // a finite number != 0 (a sensitivity carries a polarity)
  kText,      // any text (valid UTF-8 after repair)
};

struct MetadataKey {
  std::string_view key;    // as files, --set KEY=VALUE and JSON properties spell it: "load_N"
  std::string_view unit;   // of the value ("N", "rpm"; "V/m" is not in the unit table); "" text
  std::string_view group;  // the record's part: "operating_point", "slider", "gauge"; "" = top
  std::string_view field;  // its name in that part, in MetadataJson and /metadata/<group>/
  MetadataRule rule;
  std::string_view flag;         // `roughvib import`'s own flag; "" = --set KEY=VALUE only
  std::string_view description;  // the flag's help (with " [unit]") and the docs' text
  // Looser spellings a text header may use (`# Load [N]: 0.5`); with aliases_imply_unit a bare
  // number under one of them is in `unit` (`# rpm: 3600`), else it needs its unit.
  std::vector<std::string_view> aliases;
  bool aliases_imply_unit = false;
  // The record's field: `number` for numeric keys, `text` for kText.
  std::optional<double>* (*number)(Record&) = nullptr;
  std::string* (*text)(Record&) = nullptr;
};

// Every key of the canonical record, in record order (anything else lands in record.attributes);
// data_schema/record.md shows them as MetadataKeysMarkdown writes them.
std::span<const MetadataKey> MetadataKeys();
// The key named `key` (exact spelling), or nullptr.
const MetadataKey* FindMetadataKey(std::string_view key);

// The value of `k` in `record` as JSON (a number or a string), or null when it is not set.
nlohmann::json MetadataValue(const MetadataKey& k, const Record& record);

// What happens when a key already holds a different value.
enum class MetadataConflict {
  kError,     // throw roughvib::Error naming both sources and values (the default)
  kOverride,  // the new value wins; the replaced one is kept in attributes["overridden"]
};

// Sets `key` from text. `where` names the source ("run.csv:3", "--load-N"). Numeric keys must
// parse completely as finite numbers and follow their MetadataRule; a value already set to
// something different is a conflict. Other keys become record.attributes (numbers stay numbers).
// Throws roughvib::Error naming where, key and value.
void SetMetadata(Record& record, std::string_view key, std::string_view value,
                 const std::string& where, MetadataConflict conflict = MetadataConflict::kError);

// {"operating_point": {...}, "surface", "slider": {...}, "gauge": {...}, "source_file",
//  "attributes": {...}, "warnings": [...]}: absent optionals are left out.
nlohmann::json MetadataJson(const Record& record);

// A number in unit `si` (from ToSi) expressed in `key_unit` (a key's unit, which must be in the
// unit table): the value as written when the units agree, else through SI, value_SI = scale * v +
// offset, then back (one rounding each way). Precondition: ToSi(key_unit) is of si's quantity.
double InKeyUnit(double v, const SiConversion& si, std::string_view key_unit);

// What a metadata value written as text ("450 mN", "16 m/s", "0.45") gives for numeric key `k`:
// the number, then optionally its unit, converted to k.unit through the unit table. Without a
// unit the number is in `implied_unit` (k.unit when the record's own spelling names it, "" for
// a looser spelling such as `load`: then it is refused, "no unit"). `why` says why a value was
// refused, in the words `roughvib info` shows: "no unit: write it after the number, e.g. ...",
// "unit ... is not in the unit table", "... is a unit of ..., not of ...".
struct MetadataReading {
  std::optional<double> value;  // in k.unit
  std::string why;              // when !value
};
MetadataReading ReadMetadataNumber(const MetadataKey& k, std::string_view text,
                                   std::string_view implied_unit);

// A metadata entry a file states but the record does not use, and why (a CSV header line
// `# load: 450`, a MAT variable). Kept in record.attributes["metadata_not_used"] (a JSON array of
// {"key", "where", "what", "reason"}: it survives the record file and the cache) and said as a
// warning, so that `roughvib info` and the campaign's "is given neither ..." message give the same
// reason (MetadataNotUsedNote).
struct MetadataNotUsed {
  std::string key;     // the record key it would have set ("load_N"); "" when none is known
  std::string where;   // "run.csv:2", "run.mat"
  std::string what;    // "header line "# load: 450"", "variable meta.load = "450""
  std::string reason;  // "no unit: write it after the number, e.g. "450 N""
};
// Adds `n` to record.attributes["metadata_not_used"] and its warning (MetadataNotUsedWarning).
void NoteMetadataNotUsed(Record& record, const MetadataNotUsed& n);
// "<where>: <what> looks like metadata but is not understood (<reason>); not used"
std::string MetadataNotUsedWarning(const MetadataNotUsed& n);
// The entries of record.attributes["metadata_not_used"] for `key` (a malformed attribute, e.g.
// from a hand-edited record file, gives none).
std::vector<MetadataNotUsed> MetadataNotUsedOf(const Record& record, std::string_view key);
// "" when the record refused nothing for `key`; else "; the recording's line 2 `# load: 450` was
// not used: <reason>" (one clause per entry), for messages that say a key is missing.
std::string MetadataNotUsedNote(const Record& record, std::string_view key);

// The keys as the Markdown table of data_schema/record.md ("Metadata keys").
std::string MetadataKeysMarkdown();

}  // namespace roughvib::io
