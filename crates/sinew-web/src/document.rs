//! The editor's document: a creature file's TOML as JSON, written back into the file it came
//! from with that file's comments, blank lines and key order kept (`toml_edit`).
//!
//! The browser never writes TOML. It edits a JSON mirror of the file (the same keys, arrays of
//! tables as arrays of objects) and sends it back with the text it was opened from. [`merge`]
//! changes only what the document changed: a value that is equal (as a number: `1` and `1.0`
//! are equal) keeps its text and its comment; a table keeps its header comment; new keys go in
//! the file format's order. An entry of an array of tables carries [`ORIGIN`], its index in the
//! opened file, so an entry that was edited, moved or whose neighbours were deleted keeps its
//! own comments. Unchanged, a document merges back into exactly the bytes it came from.

use std::ops::Range;

use serde::Serialize;
use serde_json::{Map, Number, Value as Json};
use sinew_core::creature::SCHEMA;
use toml_edit::{ArrayOfTables, DocumentMut, InlineTable, Item, Table, Value};

/// The key an entry of an array of tables carries: its index in the file it was opened from.
pub(crate) const ORIGIN: &str = "_origin";

/// The file format's key order for the keys a document adds to a table at
/// `section` (existing keys keep their place), from the format's schema
/// ([`SCHEMA`]): a terrain feature's are `kind`, `at`, then its kind's own.
fn key_order(section: &str, object: &Map<String, Json>) -> Vec<&'static str> {
    let kind = object
        .get("kind")
        .and_then(Json::as_str)
        .and_then(|k| SCHEMA.terrain_kind(k));
    match kind {
        Some(kind) if section == "world.terrain" => SCHEMA
            .terrain_common
            .iter()
            .chain(kind.keys)
            .map(|k| k.key)
            .collect(),
        _ => SCHEMA.key_order(section),
    }
}

/// Why a document could not be turned into TOML.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub(crate) enum DocumentError {
    /// The text the document was opened from is not TOML.
    #[error("the text the document was opened from is not TOML: {0}")]
    Base(String),
    /// A value TOML cannot hold (`null` inside a list, a number too large).
    #[error("`{path}`: {problem}")]
    Value {
        /// Where, as `section.key`.
        path: String,
        /// What is wrong.
        problem: String,
    },
}

/// The TOML `text` as a document (JSON), entries of arrays of tables marked with [`ORIGIN`].
///
/// # Errors
/// The parser's message when `text` is not TOML.
pub(crate) fn to_json(text: &str) -> Result<Json, String> {
    let doc = text
        .parse::<DocumentMut>()
        .map_err(|e| e.message().to_owned())?;
    Ok(Json::Object(table_to_json(doc.as_table())))
}

fn table_to_json(table: &Table) -> Map<String, Json> {
    table
        .iter()
        .filter_map(|(k, item)| item_to_json(item).map(|v| (k.to_owned(), v)))
        .collect()
}

fn item_to_json(item: &Item) -> Option<Json> {
    match item {
        Item::None => None,
        Item::Value(v) => Some(value_to_json(v)),
        Item::Table(t) => Some(Json::Object(table_to_json(t))),
        Item::ArrayOfTables(a) => Some(Json::Array(
            a.iter()
                .enumerate()
                .map(|(i, t)| {
                    let mut o = table_to_json(t);
                    o.insert(ORIGIN.to_owned(), Json::from(i));
                    Json::Object(o)
                })
                .collect(),
        )),
    }
}

fn value_to_json(v: &Value) -> Json {
    match v {
        Value::String(s) => Json::String(s.value().clone()),
        Value::Integer(i) => Json::from(*i.value()),
        // JSON has no NaN or infinity: such a float travels as its TOML spelling.
        Value::Float(f) => Number::from_f64(*f.value()).map_or_else(
            || Json::String(f.display_repr().trim().to_owned()),
            Json::Number,
        ),
        Value::Boolean(b) => Json::Bool(*b.value()),
        Value::Datetime(d) => Json::String(d.value().to_string()),
        Value::Array(a) => Json::Array(a.iter().map(value_to_json).collect()),
        Value::InlineTable(t) => Json::Object(
            t.iter()
                .map(|(k, v)| (k.to_owned(), value_to_json(v)))
                .collect(),
        ),
    }
}

/// The TOML that `document` describes, written into `base` (the text it was opened from; empty
/// for a new file) so that everything the document did not change keeps its bytes.
///
/// # Errors
/// [`DocumentError`] when `base` is not TOML or the document holds a value TOML cannot.
pub(crate) fn merge(base: &str, document: &Map<String, Json>) -> Result<String, DocumentError> {
    let mut doc = if base.trim().is_empty() {
        DocumentMut::new()
    } else {
        base.parse::<DocumentMut>()
            .map_err(|e| DocumentError::Base(e.message().to_owned()))?
    };
    merge_table(doc.as_table_mut(), document, "")?;
    Ok(doc.to_string())
}

fn join(section: &str, key: &str) -> String {
    if section.is_empty() {
        key.to_owned()
    } else {
        format!("{section}.{key}")
    }
}

/// The document's keys in the order new keys are added: the format's order, then the rest.
fn ordered<'a>(object: &'a Map<String, Json>, section: &str) -> Vec<(&'a str, &'a Json)> {
    let order = key_order(section, object);
    let mut keys: Vec<(&str, &Json)> = object
        .iter()
        .filter(|(k, v)| k.as_str() != ORIGIN && !v.is_null())
        .map(|(k, v)| (k.as_str(), v))
        .collect();
    keys.sort_by_key(|(k, _)| order.iter().position(|o| o == k).unwrap_or(order.len()));
    keys
}

fn merge_table(
    table: &mut Table,
    object: &Map<String, Json>,
    section: &str,
) -> Result<(), DocumentError> {
    let gone: Vec<String> = table
        .iter()
        .filter(|(k, _)| object.get(*k).is_none_or(Json::is_null))
        .map(|(k, _)| k.to_owned())
        .collect();
    for key in gone {
        table.remove(&key);
    }
    for (key, json) in ordered(object, section) {
        merge_key(table, key, json, &join(section, key))?;
    }
    Ok(())
}

/// `true` for a non-empty list of objects: an array of tables.
fn is_table_list(json: &Json) -> bool {
    json.as_array()
        .is_some_and(|a| !a.is_empty() && a.iter().all(Json::is_object))
}

fn merge_key(
    table: &mut Table,
    key: &str,
    json: &Json,
    section: &str,
) -> Result<(), DocumentError> {
    if let Some(entries) = json.as_array().filter(|_| is_table_list(json)) {
        // An array of tables: entries keep their own tables (and comments) by their origin.
        let old = match table.get_mut(key) {
            Some(item @ Item::ArrayOfTables(_)) => match std::mem::take(item) {
                Item::ArrayOfTables(old) => Some(old),
                _ => None,
            },
            _ => None,
        };
        let list = table_list(old.as_ref(), entries, section)?;
        match table.get_mut(key) {
            Some(item) => *item = Item::ArrayOfTables(list),
            None => {
                table.insert(key, Item::ArrayOfTables(list));
            }
        }
        return Ok(());
    }
    let empty_list = json.as_array().is_some_and(Vec::is_empty);
    match table.get_mut(key) {
        Some(Item::ArrayOfTables(_)) if empty_list => {
            table.remove(key);
        }
        Some(Item::Table(t)) if json.is_object() => {
            if let Some(object) = json.as_object() {
                merge_table(t, object, section)?;
            }
        }
        Some(Item::Value(old)) => {
            if !same(old, json) {
                let mut new = to_value(json, section)?;
                *new.decor_mut() = old.decor().clone();
                *old = new;
            }
        }
        Some(item) => *item = Item::Value(to_value(json, section)?),
        None => {
            if let Some(object) = json.as_object() {
                let mut t = Table::new();
                merge_table(&mut t, object, section)?;
                let only_tables = t.iter().all(|(_, i)| !i.is_value());
                t.set_implicit(only_tables);
                table.insert(key, Item::Table(t));
            } else if !(empty_list && SCHEMA.key_order("").contains(&key)) {
                table.insert(key, Item::Value(to_value(json, section)?));
            }
        }
    }
    Ok(())
}

fn table_list(
    old: Option<&ArrayOfTables>,
    entries: &[Json],
    section: &str,
) -> Result<ArrayOfTables, DocumentError> {
    let mut list = ArrayOfTables::new();
    for entry in entries {
        let Some(object) = entry.as_object() else {
            continue;
        };
        let origin = object
            .get(ORIGIN)
            .and_then(Json::as_u64)
            .and_then(|i| usize::try_from(i).ok());
        let mut t: Table = origin
            .and_then(|i| old.and_then(|o| o.get(i)))
            .map_or_else(Table::new, Clone::clone);
        merge_table(&mut t, object, section)?;
        list.push(t);
    }
    Ok(list)
}

/// `true` when the TOML value means what the JSON does (numbers compared as numbers).
fn same(toml: &Value, json: &Json) -> bool {
    match (toml, json) {
        (Value::String(s), Json::String(j)) => s.value() == j,
        (Value::Boolean(b), Json::Bool(j)) => b.value() == j,
        (Value::Integer(i), Json::Number(n)) => {
            n.as_i64() == Some(*i.value()) || n.as_f64() == Some(*i.value() as f64)
        }
        (Value::Float(f), Json::Number(n)) => n.as_f64() == Some(*f.value()),
        (Value::Float(f), Json::String(j)) => !f.value().is_finite() && value_to_json(toml) == *j,
        (Value::Datetime(d), Json::String(j)) => d.value().to_string() == *j,
        (Value::Array(a), Json::Array(j)) => {
            a.len() == j.len() && a.iter().zip(j).all(|(t, j)| same(t, j))
        }
        (Value::InlineTable(t), Json::Object(j)) => {
            t.len() == j.len()
                && t.iter()
                    .all(|(k, v)| j.get(k).is_some_and(|jv| same(v, jv)))
        }
        _ => false,
    }
}

fn to_value(json: &Json, section: &str) -> Result<Value, DocumentError> {
    let key = section.rsplit('.').next().unwrap_or(section);
    Ok(match json {
        Json::Null => {
            return Err(DocumentError::Value {
                path: section.to_owned(),
                problem: "`null` has no TOML spelling; leave the key out instead".to_owned(),
            });
        }
        Json::Bool(b) => Value::from(*b),
        Json::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) if SCHEMA.is_integer_key(key) => Value::from(i),
            (_, Some(f)) => Value::from(f),
            _ => {
                return Err(DocumentError::Value {
                    path: section.to_owned(),
                    problem: format!("the number {n} is too large"),
                });
            }
        },
        Json::String(s) => Value::from(s.as_str()),
        Json::Array(items) => {
            let mut array = toml_edit::Array::new();
            for item in items {
                array.push(to_value(item, section)?);
            }
            Value::Array(array)
        }
        Json::Object(object) => {
            let mut inline = InlineTable::new();
            for (k, v) in ordered(object, section) {
                inline.insert(k, to_value(v, &join(section, k))?);
            }
            Value::InlineTable(inline)
        }
    })
}

/// The part of a creature file a byte offset falls in: the section (`particle`,
/// `world.segment`, `""` for the top level), the entry's index in its array of tables, and the
/// key whose line it is on.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub(crate) struct PartRef {
    /// `particle`, `bone`, `joint`, `spring`, `torsion_spring`, `claw`, `world`,
    /// `world.segment`, `world.terrain`, `simulation`, `senses`, or `""` (the top level).
    pub section: String,
    /// The entry's index in its array of tables (`null` for a plain table).
    pub index: Option<usize>,
    /// The key (`null` when the offset is on a header or between keys).
    pub key: Option<String>,
}

/// Every table header and key-value of `text` with the part it belongs to.
pub(crate) struct PartMap {
    headers: Vec<(usize, PartRef)>,
    entries: Vec<(Range<usize>, PartRef)>,
}

impl PartMap {
    /// Maps the parts of `text`; `None` when it is not TOML.
    pub(crate) fn new(text: &str) -> Option<Self> {
        let doc = toml_edit::Document::parse(text).ok()?;
        let mut map = Self {
            headers: Vec::new(),
            entries: Vec::new(),
        };
        map.walk(doc.as_table(), "", None);
        map.headers.sort_by_key(|(start, _)| *start);
        Some(map)
    }

    fn walk(&mut self, table: &Table, section: &str, index: Option<usize>) {
        if let Some(span) = table.span() {
            self.headers.push((
                span.start,
                PartRef {
                    section: section.to_owned(),
                    index,
                    key: None,
                },
            ));
        }
        for (key, item) in table.iter() {
            let path = join(section, key);
            match item {
                Item::Value(v) => {
                    let start = table.key(key).and_then(toml_edit::Key::span);
                    if let (Some(k), Some(v)) = (start, v.span()) {
                        self.entries.push((
                            k.start..v.end,
                            PartRef {
                                section: section.to_owned(),
                                index,
                                key: Some(key.to_owned()),
                            },
                        ));
                    }
                }
                Item::Table(t) => self.walk(t, &path, None),
                Item::ArrayOfTables(a) => {
                    for (i, t) in a.iter().enumerate() {
                        self.walk(t, &path, Some(i));
                    }
                }
                Item::None => {}
            }
        }
    }

    /// The part `offset` falls in: the narrowest key-value around it, else the last table
    /// header before it, else the top level.
    pub(crate) fn locate(&self, offset: usize) -> PartRef {
        if let Some((_, part)) = self
            .entries
            .iter()
            .filter(|(r, _)| r.start <= offset && offset < r.end.max(r.start + 1))
            .min_by_key(|(r, _)| r.len())
        {
            return part.clone();
        }
        self.headers
            .iter()
            .take_while(|(start, _)| *start <= offset)
            .last()
            .map_or_else(
                || PartRef {
                    section: String::new(),
                    index: None,
                    key: None,
                },
                |(_, part)| part.clone(),
            )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "# A test creature.\nname = \"t\" # its name\n\n[world]\nfriction = 0.8\n\n# first\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.5]\n\n# second\n[[particle]]\nname = \"b\"\nposition = [1.0, 0.5]\nmass = 2.0 # heavy\n\n[[bone]]\nbetween = [\"a\", \"b\"]\n";

    fn object(text: &str) -> Map<String, Json> {
        match to_json(text).expect("toml") {
            Json::Object(o) => o,
            other => panic!("not an object: {other}"),
        }
    }

    #[test]
    fn an_unchanged_document_gives_back_the_same_bytes() {
        for text in [
            FILE,
            include_str!("../../../examples/creatures/quadruped.toml"),
            include_str!("../../../examples/creatures/wall_climber.toml"),
            include_str!("../../../examples/creatures/torsion_crawler.toml"),
        ] {
            assert_eq!(merge(text, &object(text)).expect("merge"), text);
        }
    }

    #[test]
    fn a_changed_value_keeps_its_comment_and_the_rest_its_bytes() {
        let mut doc = object(FILE);
        doc["particle"][1]["mass"] = Json::from(3);
        let out = merge(FILE, &doc).expect("merge");
        assert_eq!(
            out,
            FILE.replace("mass = 2.0 # heavy", "mass = 3.0 # heavy")
        );
    }

    #[test]
    fn deleting_an_entry_keeps_the_others_comments() {
        let mut doc = object(FILE);
        doc["particle"].as_array_mut().expect("list").remove(0);
        doc.remove("bone");
        let out = merge(FILE, &doc).expect("merge");
        assert!(
            !out.contains("# first") && !out.contains("name = \"a\""),
            "{out}"
        );
        assert!(
            out.contains("# second\n[[particle]]\nname = \"b\""),
            "{out}"
        );
        assert!(!out.contains("[[bone]]"), "{out}");
    }

    #[test]
    fn new_parts_follow_the_format_order() {
        let doc = serde_json::json!({
            "particle": [{"mass": 1, "position": [0, 0.5], "name": "a"}],
            "name": "new",
            "simulation": {"iterations": 8},
        });
        let out = merge("", doc.as_object().expect("object")).expect("merge");
        assert_eq!(
            out,
            "name = \"new\"\n\n[simulation]\niterations = 8\n\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.5]\nmass = 1.0\n"
        );
        // And an added entry lands after its array's last entry.
        let mut doc = object(FILE);
        doc["bone"]
            .as_array_mut()
            .expect("list")
            .push(serde_json::json!({"between": ["b", "a"]}));
        let out = merge(FILE, &doc).expect("merge");
        assert!(
            out.ends_with("[[bone]]\nbetween = [\"b\", \"a\"]\n"),
            "{out}"
        );
    }

    #[test]
    fn offsets_map_to_parts() {
        let map = PartMap::new(FILE).expect("toml");
        let at = |needle: &str| map.locate(FILE.find(needle).expect("needle"));
        assert_eq!(
            at("2.0 # heavy"),
            PartRef {
                section: "particle".to_owned(),
                index: Some(1),
                key: Some("mass".to_owned())
            }
        );
        assert_eq!(at("\"b\"]").section, "bone");
        assert_eq!(at("\"b\"]").key.as_deref(), Some("between"));
        assert_eq!(at("friction").section, "world");
        assert_eq!(at("\"t\"").section, "");
        assert_eq!(at("\"t\"").key.as_deref(), Some("name"));
    }
}
