//! Expressive, emotional lip movement for talking virtual characters.
//!
//! Safe bindings to the emolip C library. Phonemes with durations go into a
//! [`Session`]; frames of the seven labial parameters (mm) and the MPEG-4
//! facial animation parameters come out as soon as they are final.
//!
//! ```
//! use emolip::{Database, EmotionId, Language, Session};
//!
//! # fn main() -> Result<(), emolip::Error> {
//! let db = Database::load_default()?;          // data/default.emodb
//! let it = Language::named("it")?;             // lang_tables/it.tsv
//! let mut session = Session::new(&db, &it)?;
//! session.set_recorded_emotion(EmotionId::Joy)?.set_tension(0.5)?;
//!
//! // "mamma", with Festival's durations (seconds)
//! for (symbol, seconds) in [("#", 0.3), ("m", 0.0505), ("a1", 0.1153), ("m", 0.0508),
//!                           ("m", 0.0479), ("a", 0.0595), ("#", 0.4)] {
//!     session.push(symbol, seconds)?;
//!     for frame in session.frames() {           // frames already final
//!         let frame = frame?;
//!         println!("{:.2} s: opening {:.2} mm", frame.time(), frame.opening());
//!     }
//! }
//! session.finish()?;
//! for frame in session.frames() {
//!     let frame = frame?;
//!     assert!(frame.faps().len() == 68);
//! }
//! assert!(session.is_done());
//! # Ok(())
//! # }
//! ```
//!
//! A [`Database`], [`Language`], [`Emotion`] and [`Rig`] are immutable and
//! `Send + Sync`: load them once and share them between sessions and
//! threads. A [`Rig`] retargets frames to another face rig's controls (ARKit
//! blend shapes, viseme weights) into a caller's slice, and a [`Cues`]
//! tracker turns them into mouth cues (Rhubarb shapes, viseme ids);
//! [`format_fap`] and [`format_csv`] write frames as the library's .fap and
//! CSV text (Python `format_fap`, `format_csv`). A session borrows its database and language table, so they outlive it by
//! construction. No callback is ever passed to C, so no panic can cross the
//! C boundary; every failure is an [`Error`] with the library's status and
//! message.
//!
//! Building: `build.rs` compiles the C library from the source tree; set
//! `EMOLIP_LIB_DIR` to link an installed one instead. The data is found by
//! the library itself, as for C and Python ([`data_dir`], [`data_path`],
//! [`find_data`]): `EMOLIP_DATA_DIR`, the installed data relative to the
//! library, the configured directory, the source tree; names (`"it"`,
//! `"light-joy"`) along `EMOLIP_PATH` and the user's data directory first.
//!
//! Indexing, as in C and Python: arrays count from 0, so FAP n is at
//! `frame.faps()[n - 1]` (Python `frame.fap[n - 1]`); FAP numbers count from
//! 1, and [`Frame::fap_value`] takes the number (Python `frame.fap_value(n)`).

#![warn(missing_docs)]

#[rustfmt::skip]
pub mod ffi;

mod data;
mod error;
mod measure;
mod readers;
mod rig;
mod session;
mod writers;

#[allow(deprecated)]
pub use data::data_dirs;
pub use data::{
    data_dir, data_names, data_path, find_data, DataKind, Database, Emotion, Fapu, Language,
    Lookup, Viseme,
};
pub use error::{status_text, Error, ErrorKind, Result};
pub use measure::{
    score_curves, Curve, Curves, DatabaseBuilder, EvalInfo, EvalSpan, Evaluation, RecordingResult,
    Rest, RestUsed, Score, Series, Style,
};
pub use readers::{phoneme_formats, sniff_phonemes, Phonemes, ReadOptions, ReadPhoneme};
pub use rig::{Cue, Cues, Rig, RigKind};
pub use session::{Frame, Frames, Param, ParamInfo, PhonemeInfo, PhonemeSettings, Session, Span};
pub use writers::{format_csv, format_fap};

/// The number of labial parameters.
pub const NLIPS: usize = ffi::EMOLIP_NLIPS as usize;
/// The number of recorded emotions.
pub const NEMOTIONS: usize = ffi::EMOLIP_NEMOTIONS as usize;
/// The number of FAPs in a frame (FAP n at index n - 1).
pub const NFAPS: usize = ffi::EMOLIP_NFAPS as usize;

/// The version of the linked library (`"0.2.0"`).
pub fn library_version() -> String {
    // SAFETY: a static string.
    unsafe { error::text(ffi::emolip_version_string()) }
}

/// The seven labial parameters, in the order of every array of seven.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(i32)]
pub enum Lip {
    /// Upper lip height: + raised (mouth opens).
    Ulh = ffi::EMOLIP_LIP_ULH,
    /// Lower lip height: + lowered (mouth opens).
    Llh = ffi::EMOLIP_LIP_LLH,
    /// Jaw opening: + lowered.
    Jaw = ffi::EMOLIP_LIP_JAW,
    /// Lip width: + corners apart.
    Lw = ffi::EMOLIP_LIP_LW,
    /// Upper lip protrusion: + forward.
    Up = ffi::EMOLIP_LIP_UP,
    /// Lower lip protrusion: + forward.
    Lp = ffi::EMOLIP_LIP_LP,
    /// Lip corners: + raised.
    Lc = ffi::EMOLIP_LIP_LC,
}

/// The name of member `value` of a generated enum table, without `prefix`.
fn member_name(members: &'static [(&'static str, i32)], prefix: &str, value: i32) -> &'static str {
    members
        .iter()
        .find(|(name, v)| *v == value && name.starts_with(prefix))
        .map(|(name, _)| &name[prefix.len()..])
        .unwrap_or("")
}

impl Lip {
    /// `"ULH"` ... `"LC"`: the header's names (`EMOLIP_LIP_ULH` ...), as the
    /// generated declarations give them.
    pub fn name(self) -> &'static str {
        member_name(ffi::emolip_lip_MEMBERS, "EMOLIP_LIP_", self as i32)
    }
}

/// The recorded emotions, in the row order of every emotion matrix.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(i32)]
pub enum EmotionId {
    /// Neutral.
    Neutral = ffi::EMOLIP_EMOTION_NEUTRAL,
    /// Joy.
    Joy = ffi::EMOLIP_EMOTION_JOY,
    /// Surprise.
    Surprise = ffi::EMOLIP_EMOTION_SURPRISE,
    /// Fear.
    Fear = ffi::EMOLIP_EMOTION_FEAR,
    /// Anger.
    Anger = ffi::EMOLIP_EMOTION_ANGER,
    /// Disgust.
    Disgust = ffi::EMOLIP_EMOTION_DISGUST,
    /// Sadness.
    Sadness = ffi::EMOLIP_EMOTION_SADNESS,
}

impl EmotionId {
    /// `"neutral"` ... `"sadness"`: the header's names
    /// (`EMOLIP_EMOTION_NEUTRAL` ...) in lower case, as the generated
    /// declarations give them.
    pub fn name(self) -> &'static str {
        static LOWER: std::sync::OnceLock<Vec<(i32, String)>> = std::sync::OnceLock::new();
        let names = LOWER.get_or_init(|| {
            ffi::emolip_emotion_id_MEMBERS
                .iter()
                .filter(|(name, _)| name.starts_with("EMOLIP_EMOTION_"))
                .map(|(name, v)| (*v, name["EMOLIP_EMOTION_".len()..].to_ascii_lowercase()))
                .collect()
        });
        names
            .iter()
            .find(|(v, _)| *v == self as i32)
            .map(|(_, n)| n.as_str())
            .unwrap_or("")
    }
}

impl std::str::FromStr for EmotionId {
    type Err = Error;

    /// A recorded emotion by name, in any letter case.
    fn from_str(s: &str) -> Result<EmotionId> {
        EmotionId::ALL
            .iter()
            .copied()
            .find(|e| e.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                Error::new(
                    ffi::EMOLIP_ERR_NOT_FOUND,
                    format!("no recorded emotion {s:?}"),
                )
            })
    }
}

impl std::fmt::Display for EmotionId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::fmt::Display for Lip {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What a phoneme or viseme is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// A silence.
    Pause,
    /// A vowel.
    Vowel,
    /// A consonant.
    Consonant,
}

impl Kind {
    fn from_raw(k: i32) -> Option<Kind> {
        match k {
            ffi::EMOLIP_KIND_PAUSE => Some(Kind::Pause),
            ffi::EMOLIP_KIND_VOWEL => Some(Kind::Vowel),
            ffi::EMOLIP_KIND_CONSONANT => Some(Kind::Consonant),
            _ => None,
        }
    }
}

/// Where a lookup's viseme came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Source {
    /// The table names a viseme the database has.
    Table,
    /// The nearest database viseme by the features.
    Nearest,
    /// The symbol is not in the table: its default entry.
    Unknown,
}

impl Source {
    fn from_raw(s: i32) -> Source {
        match s {
            ffi::EMOLIP_SOURCE_TABLE => Source::Table,
            ffi::EMOLIP_SOURCE_NEAREST => Source::Nearest,
            _ => Source::Unknown,
        }
    }
}

/// Stress given with a pushed phoneme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[repr(i32)]
pub enum Stress {
    /// As the table says (`a1`, `AH1` ...).
    #[default]
    Auto = ffi::EMOLIP_STRESS_AUTO,
    /// Unstressed.
    No = ffi::EMOLIP_STRESS_NO,
    /// Stressed.
    Yes = ffi::EMOLIP_STRESS_YES,
}

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
