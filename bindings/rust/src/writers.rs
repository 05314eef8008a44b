//! The text of the output files: frames as an ASCII MPEG-4 .fap 2.1 file or
//! as CSV of the labial parameters (Python `format_fap`, `format_csv`),
//! written by the library a block of frames a call
//! (`emolip_format_frames`).

use std::ffi::CString;
use std::os::raw::c_int;

use crate::error::{check, status_text, Error, Result};
use crate::{ffi, Frame};

/// Frames as an ASCII MPEG-4 .fap 2.1 file: the header `2.1 name fps n`,
/// then each frame's mask line and value line. `name` is one token of
/// `[A-Za-z0-9._-]`; `fps` the whole frame rate the frames were made at
/// (1 to 1000; a .fap file has no other). A frame the format cannot hold
/// (FAP 1 or 2 driven) is an error naming its index.
pub fn format_fap(frames: &[Frame], name: &str, fps: u32) -> Result<String> {
    let cname = CString::new(name)
        .map_err(|_| Error::arg(format!(".fap name {name:?}: it holds a NUL")))?;
    let fps = c_int::try_from(fps).unwrap_or(c_int::MAX); // the library says the range
    let nframes = i64::try_from(frames.len()).unwrap_or(i64::MAX);
    let mut text = header(ffi::EMOLIP_FORMAT_FAP, Some(&cname), fps, nframes)
        .map_err(|e| Error::new(e.status(), format!(".fap header {name:?} {fps}: {e}")))?;
    put_frames(ffi::EMOLIP_FORMAT_FAP, frames, &mut text)?;
    Ok(text)
}

/// Frames as CSV: the header `time,ULH,LLH,JAW,LW,UP,LP,LC`, then a row per
/// frame, seconds and millimetres with four decimals. A frame with a value
/// that is not a finite number below 10^14 is an error naming its index.
pub fn format_csv(frames: &[Frame]) -> Result<String> {
    let mut text = header(ffi::EMOLIP_FORMAT_CSV, None, 0, 0)?;
    put_frames(ffi::EMOLIP_FORMAT_CSV, frames, &mut text)?;
    Ok(text)
}

fn header(format: c_int, name: Option<&CString>, fps: c_int, nframes: i64) -> Result<String> {
    let mut buf = vec![0u8; 512];
    let mut len = 0usize;
    let name = name.map_or(std::ptr::null(), |n| n.as_ptr());
    // SAFETY: name is NULL or a NUL-terminated string; buf holds buf.len()
    // bytes.
    let status = unsafe {
        ffi::emolip_format_header(
            format,
            name,
            fps,
            nframes,
            buf.as_mut_ptr().cast(),
            buf.len(),
            &mut len,
        )
    };
    check(status, String::new)?;
    buf.truncate(len);
    Ok(String::from_utf8(buf).expect("the writers write ASCII"))
}

/// The text of the frames, appended to `out`: as many whole frames a call
/// as fill the buffer.
fn put_frames(format: c_int, frames: &[Frame], out: &mut String) -> Result<()> {
    let mut buf = vec![0u8; 1 << 16]; // a frame's text is below 1 KiB
    let mut at = 0;
    while at < frames.len() {
        let rest = &frames[at..];
        let (mut len, mut done) = (0usize, 0usize);
        // SAFETY: Frame is repr(transparent) over emolip_frame, so rest is
        // rest.len() C frames; buf holds buf.len() bytes.
        let status = unsafe {
            ffi::emolip_format_frames(
                format,
                rest.as_ptr().cast::<ffi::emolip_frame>(),
                rest.len(),
                buf.as_mut_ptr().cast(),
                buf.len(),
                &mut len,
                &mut done,
            )
        };
        out.push_str(std::str::from_utf8(&buf[..len]).expect("the writers write ASCII"));
        at += done;
        if status < 0 && !(status == ffi::EMOLIP_ERR_BUFFER && done > 0) {
            let index = frames.get(at).map_or(-1, |f| f.as_raw().index);
            return Err(Error::new(
                status,
                format!("frame {index}: {}", status_text(status)),
            ));
        }
    }
    Ok(())
}
