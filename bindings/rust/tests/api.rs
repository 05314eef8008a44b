//! The safe API end to end on the shipped data.

use emolip::{
    ffi, Database, Emotion, EmotionId, ErrorKind, Frame, Kind, Language, Lip, Param, Session,
    Source, Stress,
};

/// "mostra" (Italian), Festival's end times.
const MOSTRA: [(&str, f64); 8] = [
    ("#", 0.3000),
    ("m", 0.3632),
    ("o1", 0.4614),
    ("s", 0.5400),
    ("t", 0.6237),
    ("r", 0.6606),
    ("a", 0.7324),
    ("#", 1.1324),
];

fn durations(ends: &[(&'static str, f64)]) -> Vec<(&'static str, f64)> {
    let mut prev = 0.0;
    ends.iter()
        .map(|&(s, e)| {
            let d = e - prev;
            prev = e;
            (s, d)
        })
        .collect()
}

fn data() -> (Database, Language) {
    (
        Database::load_default().expect("default database"),
        Language::named("it").expect("it"),
    )
}

fn assert_send_sync<T: Send + Sync>() {}
fn assert_send<T: Send>() {}

#[test]
fn handles_are_send_and_sync() {
    assert_send_sync::<Database>();
    assert_send_sync::<Language>();
    assert_send_sync::<Emotion>();
    assert_send::<Session<'static>>();
}

#[test]
fn struct_sizes_match_the_library() {
    // SAFETY: plain functions without arguments.
    unsafe {
        assert_eq!(
            ffi::emolip_frame_size(),
            std::mem::size_of::<ffi::emolip_frame>()
        );
        assert_eq!(
            ffi::emolip_phoneme_size(),
            std::mem::size_of::<ffi::emolip_phoneme>()
        );
        assert_eq!(
            ffi::emolip_phoneme_info_size(),
            std::mem::size_of::<ffi::emolip_phoneme_info>()
        );
        assert_eq!(
            ffi::emolip_lookup_size(),
            std::mem::size_of::<ffi::emolip_lookup>()
        );
        assert_eq!(
            ffi::emolip_score_size(),
            std::mem::size_of::<ffi::emolip_score>()
        );
        assert_eq!(
            ffi::emolip_eval_info_size(),
            std::mem::size_of::<ffi::emolip_eval_info>()
        );
    }
    assert_eq!(emolip::library_version(), ffi::EMOLIP_VERSION_STRING);
    assert_eq!(env!("CARGO_PKG_VERSION"), ffi::EMOLIP_VERSION_STRING);
}

#[test]
fn database_introspection() {
    let (db, it) = data();
    assert!(db.viseme_count() > 10);
    let a = db.find_viseme("a").expect("viseme a");
    assert_eq!(a.kind, Kind::Vowel);
    assert_eq!(a.points, 3);
    assert_eq!(db.visemes().count(), db.viseme_count());
    assert!(db.has_emotion(EmotionId::Joy));
    assert!(!db.contexts().is_empty());
    let (t, _v) = db
        .target(EmotionId::Neutral, a.index, 1, Lip::Llh, 0)
        .expect("target");
    assert!((0.0..=1.0).contains(&t));
    assert!(
        db.duration(EmotionId::Neutral, a.index, 1)
            .expect("duration")
            > 0.0
    );
    assert!(db.default_fapu().mw0 > 0.0);
    assert_eq!(it.name(), "it");
    assert!(it.symbols().any(|s| s == "a1"));
    let look = it.lookup(&db, "a1").expect("lookup");
    assert_eq!(look.kind, Kind::Vowel);
    assert_eq!(look.source, Source::Table);
    assert_eq!(look.visemes, vec![a.index]);
    assert_eq!(it.lookup(&db, "#").expect("pause").kind, Kind::Pause);
}

#[test]
fn a_whole_utterance() {
    let (db, it) = data();
    let mut s = Session::new(&db, &it).expect("session");
    let frames = s.synthesize(&durations(&MOSTRA)).expect("frames");
    // 1.1324 s at 25 fps
    assert_eq!(frames.len() as u64, s.total_frames().expect("total"));
    assert!(frames.len() >= 28);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f.index(), i as u64);
        assert!((f.time() - i as f64 / 25.0).abs() < 1e-9);
        assert!(f.lips().iter().all(|v| v.is_finite()));
    }
    let open = frames.iter().map(Frame::opening).fold(f64::MIN, f64::max);
    assert!(open > 1.0, "the mouth opens on o1 and a: {open}");
    assert!(s.is_done());
    // A finished session refuses more input, with the library's message.
    let err = s.push("a", 0.1).expect_err("push after finish");
    assert_eq!(err.kind(), ErrorKind::State);
    assert!(!err.to_string().is_empty());
}

#[test]
fn streaming_gives_the_same_frames_as_one_block() {
    let (db, it) = data();
    let phonemes = durations(&MOSTRA);
    let mut batch = Session::new(&db, &it).expect("session");
    let all = batch.synthesize(&phonemes).expect("frames");

    let mut stream = Session::new(&db, &it).expect("session");
    let mut got = Vec::new();
    for (sym, d) in &phonemes {
        stream.push(sym, *d).expect("push");
        for f in stream.frames() {
            got.push(f.expect("frame"));
        }
    }
    let before_finish = got.len();
    stream.finish().expect("finish");
    got.extend(stream.frames().map(|f| f.expect("frame")));
    assert!(before_finish > 0, "frames are released before the end");
    assert_eq!(got.len(), all.len());
    for (a, b) in got.iter().zip(&all) {
        assert_eq!(a.as_raw().index, b.as_raw().index);
        assert_eq!(a.lips(), b.lips());
        assert_eq!(a.faps(), b.faps());
        assert_eq!(a.mask(), b.mask());
    }
}

#[test]
fn settings_change_the_frames() {
    let (db, it) = data();
    let phonemes = durations(&MOSTRA);
    let mut neutral = Session::new(&db, &it).expect("session");
    let a = neutral.synthesize(&phonemes).expect("frames");
    let mut joy = Session::new(&db, &it).expect("session");
    joy.set_emotion(&Emotion::recorded(EmotionId::Joy).expect("joy"))
        .expect("emotion");
    joy.set_tension(1.0)
        .expect("tension")
        .set_fps(50.0)
        .expect("fps");
    assert_eq!(joy.get(Param::Fps).expect("fps"), 50.0);
    let b = joy.synthesize(&phonemes).expect("frames");
    assert!(b.len() > a.len());
    let err = joy
        .set_fps(30.0)
        .expect_err("settings are fixed once phonemes are pushed");
    assert_eq!(err.kind(), ErrorKind::State);
    joy.reset().expect("reset");
    assert_eq!(
        joy.get(Param::Fps).expect("fps"),
        50.0,
        "reset keeps the settings"
    );
    assert_eq!(
        joy.set_fps(0.0).expect_err("out of range").kind(),
        ErrorKind::Range
    );
    let err = joy.set(Param::Tension, f64::NAN).expect_err("NaN");
    assert_eq!(err.kind(), ErrorKind::Range);
    // the lead of the lips: the database's unless set
    let mut s = Session::new(&db, &it).expect("session");
    assert_eq!(s.get(Param::Lead).expect("lead"), -1.0);
    s.set_lead(Some(0.05)).expect("lead");
    assert_eq!(s.get(Param::Lead).expect("lead"), 0.05);
    assert_eq!(
        s.set_lead(Some(0.5)).expect_err("out of range").kind(),
        ErrorKind::Range
    );
    let c = s.synthesize(&phonemes).expect("frames");
    assert_eq!(c.len(), a.len());
    assert!(
        c.iter().zip(&a).any(|(x, y)| x.lips() != y.lips()),
        "another lead moves the curves"
    );
}

#[test]
fn phoneme_infos() {
    let (db, it) = data();
    let mut s = Session::new(&db, &it).expect("session");
    s.set_info(true).expect("info");
    s.synthesize(&durations(&MOSTRA)).expect("frames");
    let infos = s.infos().expect("infos");
    assert_eq!(infos.len(), MOSTRA.len());
    let st = &infos[3];
    assert_eq!(st.symbol, "s");
    assert_eq!(st.kind, Kind::Consonant);
    assert!(st.k.is_some(), "a consonant between vowels has k");
    assert!(!st.fallback());
    let o = &infos[2];
    assert_eq!(o.kind, Kind::Vowel);
    assert!(o.stressed);
    assert!(o.k.is_none());
    assert!(o.targets.iter().all(|t| !t.is_empty()));
}

#[test]
fn unknown_symbols_fall_back_with_a_warning() {
    let (db, it) = data();
    let mut s = Session::new(&db, &it).expect("session");
    s.push("#", 0.2).expect("push");
    s.push_with_stress("qq", 0.1, Stress::Yes)
        .expect("unknown symbols are not errors");
    assert_eq!(s.fallbacks(), 1);
    assert!(!s.last_warning().is_empty());
    let err = s.push("a\0b", 0.1).expect_err("NUL");
    assert_eq!(err.kind(), ErrorKind::InvalidArgument);
    let err = s.push("a", -1.0).expect_err("negative duration");
    assert_eq!(err.kind(), ErrorKind::Range);
}

#[test]
fn emotions() {
    let joy = Emotion::named("joy").expect("joy");
    assert_eq!(joy.name(), "joy");
    assert_eq!(joy.matrix()[EmotionId::Joy as usize], [1.0; 7]);
    let half =
        Emotion::mix("half", &[(EmotionId::Neutral, 0.5), (EmotionId::Joy, 0.5)]).expect("mix");
    assert_eq!(half.matrix()[0][3], 0.5);
    let bad = Emotion::from_matrix("bad", &[[1.0; 7]; 7]).expect_err("columns sum to 7");
    assert_eq!(bad.kind(), ErrorKind::Range);
    assert!(Emotion::named("light-joy").is_ok(), "a shipped matrix");
    assert_eq!(
        Emotion::named("nope").expect_err("none").kind(),
        ErrorKind::NotFound
    );
    assert_eq!(
        "Sadness".parse::<EmotionId>().expect("parse"),
        EmotionId::Sadness
    );
}

#[test]
fn loader_errors_name_the_file_and_line() {
    let err = Database::from_bytes_named(b"emolip-db 1\nbogus line\n", "mine.emodb")
        .expect_err("malformed");
    assert!(err.status() < 0);
    assert!(err.message().starts_with("mine.emodb:"), "{err}");
    let err = Language::load("/nonexistent/x.tsv").expect_err("missing");
    assert_eq!(err.kind(), ErrorKind::Io);
    let err = Language::named("xx").expect_err("not shipped");
    assert_eq!(err.kind(), ErrorKind::NotFound);
}

#[test]
fn one_database_many_threads() {
    let (db, it) = data();
    let phonemes = durations(&MOSTRA);
    let reference = Session::new(&db, &it)
        .expect("session")
        .synthesize(&phonemes)
        .expect("frames");
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|_| {
                scope.spawn(|| {
                    let mut s = Session::new(&db, &it).expect("session");
                    s.synthesize(&phonemes).expect("frames")
                })
            })
            .collect();
        for h in handles {
            let frames = h.join().expect("thread");
            assert_eq!(frames.len(), reference.len());
            assert!(frames
                .iter()
                .zip(&reference)
                .all(|(a, b)| a.lips() == b.lips()));
        }
    });
}

fn same_frames(a: &[Frame], b: &[Frame]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.index() == y.index()
                && x.lips().iter().zip(y.lips()).all(|(p, q)| p.to_bits() == q.to_bits())
                && x.faps() == y.faps()
        })
}

#[test]
fn settings_change_between_pushes() {
    let (db, it) = data();
    let ph = durations(&MOSTRA);
    let joy = Emotion::recorded(EmotionId::Joy).unwrap();
    let mut s = Session::new(&db, &it).unwrap();
    s.set_info(true).unwrap().set_transition(0.0).unwrap();
    s.push_many(&ph[..4]).unwrap();
    s.set_emotion(&joy).unwrap().set_tension(1.0).unwrap();
    let err = s.set(Param::Fps, 50.0).unwrap_err();
    assert_eq!(err.kind(), ErrorKind::State);
    assert!(err.message().contains("whole utterance"), "{}", err.message());
    s.push_many(&ph[4..]).unwrap();
    s.finish().unwrap();
    let frames: Vec<Frame> = s.frames().collect::<Result<_, _>>().unwrap();
    assert_eq!(s.changes(), 1);
    for info in s.infos().unwrap() {
        let joyful = info.index >= 4;
        assert_eq!(info.settings.change, u64::from(joyful));
        assert_eq!(info.settings.weight, 1.0);
        assert_eq!(info.settings.weight_of(EmotionId::Joy, Lip::Lc), if joyful { 1.0 } else { 0.0 });
        assert_eq!(info.settings.tension, if joyful { 1.0 } else { 0.0 });
    }
    let mut plain = Session::new(&db, &it).unwrap();
    let reference = plain.synthesize(&ph).unwrap();
    assert!(same_frames(&frames[..8], &reference[..8]));
    assert!(!same_frames(&frames[20..25], &reference[20..25]));
}

#[test]
fn synthesize_with_spans() {
    let (db, it) = data();
    let ph = durations(&MOSTRA);
    let joy = Emotion::recorded(EmotionId::Joy).unwrap();
    let mut s = Session::new(&db, &it).unwrap();
    let plain = s.synthesize(&ph).unwrap();
    let spans = s.synthesize_with_spans(&ph, &[emolip::Span::emotion(0.54, 9.0, &joy)]).unwrap();
    assert!(same_frames(&spans[..8], &plain[..8]));
    assert!(!same_frames(&spans, &plain));
    // the settings are those of before for the next utterance
    assert!(same_frames(&s.synthesize(&ph).unwrap(), &plain));
    let all_joy = s.synthesize_with_spans(&ph, &[emolip::Span::emotion(0.0, 9.0, &joy)]).unwrap();
    let mut j = Session::new(&db, &it).unwrap();
    j.set_emotion(&joy).unwrap();
    assert!(same_frames(&all_joy, &j.synthesize(&ph).unwrap()));
    let half = s
        .synthesize_with_spans(&ph, &[emolip::Span::emotion(0.0, 9.0, &joy).with_intensity(0.5)])
        .unwrap();
    assert!(!same_frames(&half, &all_joy) && !same_frames(&half, &plain));
    assert!(s.set_emotion_intensity(&joy, 2.0).is_err());
    assert_eq!(s.get(Param::Transition).unwrap(), 0.25);
}

#[test]
fn names_come_from_the_generated_declarations() {
    // the same names as the library's own tables
    for lip in Lip::ALL {
        // SAFETY: a static string for a parameter in range.
        let c = unsafe { std::ffi::CStr::from_ptr(ffi::emolip_lip_name(lip as i32)) };
        assert_eq!(lip.name(), c.to_str().unwrap());
    }
    for e in EmotionId::ALL {
        // SAFETY: as above.
        let c = unsafe { std::ffi::CStr::from_ptr(ffi::emolip_emotion_id_name(e as i32)) };
        assert_eq!(e.name(), c.to_str().unwrap());
    }
    // every member of the enums has its variant (the count sentinel aside)
    assert_eq!(ffi::emolip_lip_MEMBERS.len() - 1, Lip::ALL.len());
    assert_eq!(ffi::emolip_emotion_id_MEMBERS.len() - 1, EmotionId::ALL.len());
}

#[test]
fn the_library_finds_the_data() {
    let dir = emolip::data_dir().expect("a data directory");
    assert!(dir.join("default.emodb").is_file() || dir.join("data/default.emodb").is_file());
    assert!(emolip::data_path().contains(&dir));
    let it = emolip::find_data(emolip::DataKind::Language, "IT").expect("it, in any case");
    assert!(it.ends_with("lang_tables/it.tsv"));
    assert!(emolip::data_names(emolip::DataKind::Rig).contains(&"arkit".to_string()));
    assert!(emolip::find_data(emolip::DataKind::Language, "../it").is_none());
    assert_eq!(Language::named("EN").unwrap().name(), "en");
    let err = Language::named("xx").unwrap_err();
    assert_eq!(err.kind(), ErrorKind::NotFound);
    assert!(err.message().contains("searched:"), "{}", err.message());
}

#[test]
fn fap_numbers_and_the_frame_rate() {
    let (db, it) = data();
    let mut s = Session::new(&db, &it).unwrap();
    s.set_fps(50.0).unwrap();
    assert_eq!(s.fps(), 50.0);
    let frames = s.synthesize(&durations(&MOSTRA)).unwrap();
    let f = &frames[frames.len() / 2];
    // FAP 5 by number, at index 4 of the array
    assert_eq!(f.fap_value(5), Some(f.faps()[4]));
    assert_eq!(f.fap_value(0), None);
    assert_eq!(f.fap_value(69), None);
    assert_eq!(f.fap_value(1), None); // FAP 1 (visemes) is never driven
}

#[test]
fn the_settings_table() {
    let t = Param::Tension.info();
    assert_eq!(t.name, "tension");
    assert_eq!((t.min, t.max, t.default), (-1.0, 1.0, Some(0.0)));
    assert!(t.changes);
    assert_eq!(t.names[2], ("strong".to_string(), 1.0));
    assert!(t.aliases.iter().any(|(n, v)| n == "medium" && *v == 0.0));
    assert_eq!(Param::Tension.parse("Strong").unwrap(), 1.0);
    assert_eq!(Param::Articulation.parse("normal").unwrap(), 0.0);
    assert_eq!(Param::Rate.parse("auto").unwrap(), 0.0);
    assert_eq!(Param::FapuMw0.info().default, None);
    assert!(Param::Tension.parse("loud").unwrap_err().message().contains("light"));
    let (db, it) = data();
    let mut s = Session::new(&db, &it).unwrap();
    s.set(Param::Tension, Param::Tension.parse("tense").unwrap()).unwrap();
    assert_eq!(s.get(Param::Tension).unwrap(), 1.0);
}

#[test]
fn a_language_chooses_the_table_of_its_phone_set() {
    // SAMPA English: en-sampa, whose V is a vowel (en folds it to v)
    let (name, known) = Language::choose("en", &["_", "D", "V", "k", "{", "t", "_"]).unwrap();
    assert_eq!(name, "en-sampa");
    assert!((known - 1.0).abs() < 1e-12, "{known}");
    // ARPAbet with stress digits: en itself
    let (name, _) = Language::choose("en", &["HH", "AH0", "L", "OW1"]).unwrap();
    assert_eq!(name, "en");
    // TIMIT's closures
    let (name, _) = Language::choose("en", &["h#", "bcl", "b", "iy", "epi", "h#"]).unwrap();
    assert_eq!(name, "en-timit");
    // an alias names a table, not a language
    assert_eq!(Language::named("en-arpabet").unwrap().name(), "en");
    let err = Language::choose("xx", &["a"]).expect_err("no such language");
    assert!(err.to_string().contains("no language table \"xx\""), "{err}");
    // the marks rule of the IPA tables
    let ipa = Language::named("en-ipa").unwrap();
    assert_eq!(ipa.matches("t\u{2b0}").as_deref(), Some("t"));
    assert_eq!(ipa.matches("\u{1c3}"), None); // a click: not English
}

/// One frame's text as emolip_format_frame writes it.
fn frame_text(format: i32, frame: &Frame) -> String {
    let mut buf = vec![0u8; 4096];
    let mut len = 0usize;
    // SAFETY: a frame and a buffer of buf.len() bytes, borrowed for the call.
    let status = unsafe {
        ffi::emolip_format_frame(
            format,
            frame.as_raw(),
            buf.as_mut_ptr().cast(),
            buf.len(),
            &mut len,
        )
    };
    assert_eq!(status, 0);
    String::from_utf8(buf[..len].to_vec()).unwrap()
}

#[test]
fn writers_give_the_text_of_one_frame_at_a_time() {
    let (db, it) = data();
    let mut s = Session::new(&db, &it).unwrap();
    let frames = s.synthesize(&durations(&MOSTRA)).unwrap();
    // past the binding's buffer (64 KiB): more than one call
    let many: Vec<Frame> = (0..12).flat_map(|_| frames.iter().copied()).collect();
    let fap = emolip::format_fap(&many, "mostra", 25).unwrap();
    assert!(fap.len() > 1 << 16);
    let (head, body) = fap.split_once('\n').unwrap();
    assert_eq!(head, format!("2.1 mostra 25 {}", many.len()));
    let one: String = many.iter().map(|f| frame_text(ffi::EMOLIP_FORMAT_FAP, f)).collect();
    assert_eq!(body, one);
    let csv = emolip::format_csv(&many).unwrap();
    let (head, body) = csv.split_once('\n').unwrap();
    assert_eq!(head, "time,ULH,LLH,JAW,LW,UP,LP,LC");
    let one: String = many.iter().map(|f| frame_text(ffi::EMOLIP_FORMAT_CSV, f)).collect();
    assert_eq!(body, one);
    assert_eq!(emolip::format_csv(&[]).unwrap(), "time,ULH,LLH,JAW,LW,UP,LP,LC\n");

    // a frame the format cannot hold: an error naming its index
    let mut raw = *frames[5].as_raw();
    raw.mask[0] = 1; // FAP 1, visemes
    // SAFETY: Frame is repr(transparent) over emolip_frame.
    let bad: Frame = unsafe { std::mem::transmute(raw) };
    let mut block = frames.clone();
    block[5] = bad;
    let e = emolip::format_fap(&block, "mostra", 25).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidArgument);
    assert!(e.message().starts_with("frame 5:"), "{}", e.message());
    raw = *frames[2].as_raw();
    raw.time = f64::NAN;
    // SAFETY: as above.
    block[2] = unsafe { std::mem::transmute(raw) };
    let e = emolip::format_csv(&block).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Range);
    let e = emolip::format_fap(&frames, "two words", 25).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidArgument);
    let e = emolip::format_fap(&frames, "mostra", 0).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Range);
}
