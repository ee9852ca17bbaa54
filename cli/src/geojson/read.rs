//! GeoJSON objects streamed from the input, each JSON object kept as its members' raw text in
//! their order (so ids, properties and foreign members go out as they came): a
//! FeatureCollection's features one by one (parsed on a thread as they arrive), a lone Feature
//! or geometry, or a GeoJSON Text Sequence (RFC 8142: one text per line, each line optionally
//! after an RS character).

use std::fmt;
use std::io::{BufRead, BufReader, Read};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::value::RawValue;

/// A JSON object's members, in order, each value as its raw text.
pub type Object = Vec<(String, Box<RawValue>)>;

/// What the input holds, in order.
pub enum Item {
    /// A member of the top-level FeatureCollection other than `features`; `before` when it
    /// came before the features.
    Member { name: String, value: Box<RawValue>, before: bool },
    /// A feature of the collection, or a line of a sequence.
    Feature(Object),
    /// The whole input: a lone Feature or geometry.
    Whole(Object),
}

/// The input's items, read on a thread.
pub struct Items {
    rx: Receiver<Result<Item, String>>,
}

impl Items {
    /// Reads `input` (named `source` in messages), a FeatureCollection, Feature or geometry
    /// when `sequence` is false, else a GeoJSON Text Sequence.
    pub fn spawn(input: Box<dyn Read + Send>, source: &str, sequence: bool) -> Items {
        let (tx, rx) = sync_channel(256);
        let source = source.to_string();
        std::thread::spawn(move || {
            let input = BufReader::with_capacity(1 << 16, input);
            let result = if sequence { read_sequence(input, &source, &tx) } else { read_text(input, &source, &tx) };
            if let Err(e) = result {
                let _ = tx.send(Err(e));
            }
        });
        Items { rx }
    }

    /// The next item; `None` at the end of the input.
    pub fn next(&mut self) -> Result<Option<Item>, String> {
        match self.rx.recv() {
            Ok(item) => item.map(Some),
            Err(_) => Ok(None),
        }
    }
}

/// Reads one GeoJSON text: a FeatureCollection streamed feature by feature, or a lone object.
fn read_text(input: impl Read, source: &str, tx: &SyncSender<Result<Item, String>>) -> Result<(), String> {
    let mut de = serde_json::Deserializer::from_reader(input);
    let seed = TopLevel { tx };
    let at = |e: serde_json::Error| match (e.is_eof(), e.line(), e.column()) {
        (true, 1, 0) => format!("{source} is empty: expected a GeoJSON object"),
        _ => format!("{source}: {e}"),
    };
    let whole = de.deserialize_map(seed).map_err(at)?;
    de.end().map_err(at)?;
    if let Some(object) = whole {
        let _ = tx.send(Ok(Item::Whole(object)));
    }
    Ok(())
}

/// Reads a GeoJSON Text Sequence: each non-blank line (after an optional RS) a Feature or
/// geometry.
fn read_sequence(mut input: impl BufRead, source: &str, tx: &SyncSender<Result<Item, String>>) -> Result<(), String> {
    let mut line = Vec::new();
    for number in 1.. {
        line.clear();
        if input.read_until(b'\n', &mut line).map_err(|e| format!("cannot read {source}: {e}"))? == 0 {
            return Ok(());
        }
        let text = line.strip_prefix(b"\x1e").unwrap_or(&line);
        if text.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        let object: ObjectText =
            serde_json::from_slice(text).map_err(|e| format!("{source}: line {number}: {}", without_position(&e)))?;
        if tx.send(Ok(Item::Feature(object.0))).is_err() {
            return Ok(());
        }
    }
    Ok(())
}

/// A serde_json error without its "at line 1 column N" (a sequence names its own line).
fn without_position(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(at) => text[..at].to_string(),
        None => text,
    }
}

/// A JSON object read as its members' raw text.
pub struct ObjectText(pub Object);

impl<'de> de::Deserialize<'de> for ObjectText {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ObjectText;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a GeoJSON object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ObjectText, A::Error> {
                let mut members = Vec::new();
                while let Some(name) = map.next_key::<String>()? {
                    members.push((name, map.next_value::<Box<RawValue>>()?));
                }
                Ok(ObjectText(members))
            }
        }
        d.deserialize_map(V)
    }
}

/// The top-level object: its members kept until `features` shows it is a collection (then they
/// and the features go out as they come); otherwise the whole object.
struct TopLevel<'a> {
    tx: &'a SyncSender<Result<Item, String>>,
}

impl<'de> DeserializeSeed<'de> for TopLevel<'_> {
    type Value = Option<Object>;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for TopLevel<'_> {
    type Value = Option<Object>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a GeoJSON object (a FeatureCollection, Feature or geometry)")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut members: Object = Vec::new();
        let mut collection = false;
        while let Some(name) = map.next_key::<String>()? {
            if name == "features" && !collection {
                collection = true;
                for (name, value) in members.drain(..) {
                    let _ = self.tx.send(Ok(Item::Member { name, value, before: true }));
                }
                map.next_value_seed(Features { tx: self.tx })?;
                continue;
            }
            let value = map.next_value::<Box<RawValue>>()?;
            if collection {
                let _ = self.tx.send(Ok(Item::Member { name, value, before: false }));
            } else {
                members.push((name, value));
            }
        }
        Ok((!collection).then_some(members))
    }
}

/// A FeatureCollection's `features`, sent one by one.
struct Features<'a> {
    tx: &'a SyncSender<Result<Item, String>>,
}

impl<'de> DeserializeSeed<'de> for Features<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Features<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of features")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        while let Some(feature) = seq.next_element::<ObjectText>()? {
            if self.tx.send(Ok(Item::Feature(feature.0))).is_err() {
                return Err(de::Error::custom("the output stopped"));
            }
        }
        Ok(())
    }
}
