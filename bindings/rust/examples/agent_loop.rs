//! An agent loop: phonemes arrive one by one (here from a thread standing in
//! for a speech front end), each is pushed as soon as it arrives, and every
//! frame is printed the moment the engine releases it, long before the
//! utterance ends. One database and one language table are loaded once and
//! could serve any number of such loops at once.
//!
//!     cargo run --example agent_loop [-- EMOTION]

use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

use emolip::{Database, Emotion, Language, Session};

/// "good morning" as Festival's English voice segments it: (phone, end time in s).
const GOOD_MORNING: [(&str, f64); 11] = [
    ("pau", 0.2200),
    ("g", 0.3020),
    ("uh", 0.3890),
    ("d", 0.4279),
    ("m", 0.5069),
    ("ao", 0.6665),
    ("r", 0.7344),
    ("n", 0.7846),
    ("ax", 0.8352),
    ("ng", 0.9173),
    ("pau", 1.1373),
];

fn main() -> Result<(), emolip::Error> {
    let emotion = std::env::args().nth(1).unwrap_or_else(|| "joy".to_string());
    let db = Database::load_default()?;
    let en = Language::named("en")?;
    let mut session = Session::new(&db, &en)?;
    session
        .set_emotion(&Emotion::named(&emotion)?)?
        .set_fps(25.0)?;

    // The front end: sends each phoneme with its duration, a little apart.
    let (tx, rx) = mpsc::channel::<(&'static str, f64)>();
    let front_end = thread::spawn(move || {
        let mut previous = 0.0;
        for (phone, end) in GOOD_MORNING {
            thread::sleep(Duration::from_millis(15));
            if tx.send((phone, end - previous)).is_err() {
                return;
            }
            previous = end;
        }
    });

    let start = Instant::now();
    println!(
        "{:>8}  {:>5} {:>7}  {:>7} {:>7} {:>7}",
        "arrival", "frame", "time", "opening", "width", "protr."
    );
    let show = |session: &mut Session<'_>| -> Result<(), emolip::Error> {
        for frame in session.frames() {
            let f = frame?;
            println!(
                "{:>6.1}ms  {:>5} {:>6.2}s  {:>7.2} {:>7.2} {:>7.2}",
                start.elapsed().as_secs_f64() * 1000.0,
                f.index(),
                f.time(),
                f.opening(),
                f.lip(emolip::Lip::Lw),
                f.lip(emolip::Lip::Up),
            );
        }
        Ok(())
    };
    for (phone, seconds) in rx {
        session.push(phone, seconds)?;
        println!(
            "-- pushed {phone:<3} ({:.0} ms); {} phoneme(s) held as lookahead",
            seconds * 1000.0,
            session.pending()
        );
        show(&mut session)?;
    }
    session.finish()?;
    println!("-- finished");
    show(&mut session)?;
    front_end.join().expect("the front end thread");
    println!(
        "{} frames, {} phonemes",
        session.frames_pulled(),
        session.phonemes_pushed()
    );
    Ok(())
}
