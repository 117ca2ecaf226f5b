//! Slots of an engine's own lit material, for the hosts whose material outputs feed it
//! (`bevy-lit`, `three-tsl`): each output's name, the types it takes and what it feeds.

use crate::types::ValueType;

/// One slot: the output's name, the types it takes and what it feeds (the reflection's
/// `slots`).
pub struct Slot {
    pub output: &'static str,
    pub types: &'static [ValueType],
    pub feeds: &'static str,
}

/// Whether `slots` take output `output` of type `ty`: `Ok(true)` when one does, `Ok(false)`
/// when none has that name (the host says why), `Err` naming the types the slot takes, as
/// `engine` (`"Bevy's"`) calls it.
pub fn check_slot(
    slots: &[Slot],
    output: &str,
    ty: ValueType,
    engine: &str,
) -> Result<bool, String> {
    match slots.iter().find(|s| s.output == output) {
        Some(slot) if slot.types.contains(&ty) => Ok(true),
        Some(slot) => Err(format!(
            "{engine} {} takes {}, the output is {ty}",
            slot.feeds,
            slot.types
                .iter()
                .map(|t| t.to_string())
                .collect::<Vec<_>>()
                .join(" or ")
        )),
        None => Ok(false),
    }
}

/// The slots' output names, comma separated.
pub fn slot_names(slots: &[Slot]) -> String {
    slots
        .iter()
        .map(|s| s.output)
        .collect::<Vec<_>>()
        .join(", ")
}
