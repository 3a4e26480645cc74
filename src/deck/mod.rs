//! Model decks: TOML in, a validated [`Deck`] out, or a [`DeckError`] that names the file,
//! the line, the key and what was expected (several problems at once where possible).

mod build;
mod error;
mod measured;
pub(crate) mod parts;
mod schema;
mod validate;

pub use build::{build, BeamInfo, Built, FrameInfo, LayerCell, ModelView, SpringCell};
pub use error::{compact_numbers, DeckError, Issue, KeyPath, Locator, Seg};
pub use parts::{planar_vehicle, Parts, WheelRail};
pub use schema::*;

use std::path::Path;

/// The HSLM-A train of a deck name "hslm_a1" … "hslm_a10".
pub fn hslm(name: &str) -> Option<vehicle::axles::Hslm> {
    name.strip_prefix("hslm_a")?
        .parse()
        .ok()
        .and_then(vehicle::axles::Hslm::a)
}

/// Reads and validates a deck file.
pub fn load(path: &Path) -> Result<Deck, DeckError> {
    let file = path.display().to_string();
    let text = crate::files::read_input(path)
        .map_err(|e| DeckError::plain(&file, format!("cannot read the deck: {e}")))?;
    parse(&text, &file)
}

/// Parses and validates deck text; `file` names it in messages.
pub fn parse(text: &str, file: &str) -> Result<Deck, DeckError> {
    let loc = Locator::new(text);
    let de = toml::Deserializer::parse(text).map_err(|e| DeckError {
        file: file.to_string(),
        issues: vec![loc.issue(
            KeyPath::default(),
            format!("TOML syntax: {}", e.message()),
            e.span(),
        )],
    })?;
    let deck: Deck = serde_path_to_error::deserialize(de).map_err(|e| {
        let key = KeyPath(
            e.path()
                .iter()
                .filter_map(|s| match s {
                    serde_path_to_error::Segment::Seq { index } => Some(Seg::Index(*index)),
                    serde_path_to_error::Segment::Map { key } => Some(Seg::Key(key.clone())),
                    _ => None,
                })
                .collect(),
        );
        let inner = e.into_inner();
        DeckError {
            file: file.to_string(),
            issues: vec![loc.issue(key, inner.message().to_string(), inner.span())],
        }
    })?;
    let mut deck = deck;
    deck.dir = Path::new(file)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let placed = validate::place_beams(&mut deck, &loc);
    if !placed.is_empty() {
        return Err(DeckError {
            file: file.to_string(),
            issues: placed,
        });
    }
    let issues = validate::validate(&deck, &loc);
    if issues.is_empty() {
        deck.parts = parts::resolve(&mut deck).map_err(|(key, e)| DeckError {
            file: file.to_string(),
            issues: vec![loc.issue(key, e, None)],
        })?;
        let issues = validate::resolved(&deck, &loc);
        if !issues.is_empty() {
            return Err(DeckError {
                file: file.to_string(),
                issues,
            });
        }
        Ok(deck)
    } else {
        Err(DeckError {
            file: file.to_string(),
            issues,
        })
    }
}

/// The deck's JSON Schema (draft 2020-12), generated from the deck types by schemars:
/// every table and key with its doc comment (units, defaults), types, the names an enum
/// takes and no unknown keys. `vbi schema` prints it; docs/vbi-deck.schema.json is a copy
/// for editors (TOML language servers such as Taplo and Even Better TOML read it).
pub fn json_schema() -> serde_json::Value {
    let mut schema = schemars::schema_for!(Deck);
    schema.insert(
        "title".into(),
        serde_json::json!(format!("vbi deck ({})", env!("CARGO_PKG_VERSION"))),
    );
    schema.insert(
        "description".into(),
        serde_json::json!(
            "A vbi model deck (TOML): structure, vehicles, trains, controllers and analyses; SI units (N, m, kg, s), docs/deck.md."
        ),
    );
    schema.to_value()
}
