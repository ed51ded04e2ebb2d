//! The first stage of checking a URDF: the raw text, read by a streaming (non-recursive) XML
//! reader before anything builds a tree from it (see `urdf_check`).

use quick_xml::events::Event;

use super::error::HandError;

/// Largest URDF file accepted (bytes).
pub const MAX_URDF_BYTES: usize = 1 << 20;
/// Largest number of XML elements accepted.
pub const MAX_URDF_ELEMENTS: usize = 4_000;
/// Deepest element nesting accepted (`<robot>` is depth 1).
pub const MAX_URDF_DEPTH: usize = 16;

fn line_of(text: &str, offset: u64) -> usize {
    let end = (offset as usize).min(text.len());
    text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Checks the raw text: size, well-formedness, element count, nesting depth,
/// exactly one root element `<robot>`, no DOCTYPE (entity declarations).
pub fn scan_xml(text: &str, file: &str) -> Result<(), HandError> {
    let xml_err = |reason: String| HandError::Xml { file: file.to_string(), reason };
    if text.len() > MAX_URDF_BYTES {
        return Err(xml_err(format!("the file has {} bytes; at most {MAX_URDF_BYTES} are accepted", text.len())));
    }
    let mut reader = quick_xml::Reader::from_str(text);
    let (mut depth, mut elements, mut roots) = (0usize, 0usize, 0usize);
    loop {
        let at = reader.buffer_position();
        let event = reader
            .read_event()
            .map_err(|e| xml_err(format!("line {}: {e}", line_of(text, reader.error_position()))))?;
        let mut open = |name: &[u8], depth: usize| -> Result<(), HandError> {
            elements += 1;
            if elements > MAX_URDF_ELEMENTS {
                return Err(xml_err(format!("line {}: more than {MAX_URDF_ELEMENTS} XML elements", line_of(text, at))));
            }
            if depth > MAX_URDF_DEPTH {
                return Err(xml_err(format!(
                    "line {}: elements nested deeper than {MAX_URDF_DEPTH} levels",
                    line_of(text, at)
                )));
            }
            if depth == 1 {
                roots += 1;
                if name != b"robot" {
                    return Err(xml_err(format!(
                        "line {}: the root element must be <robot>, found <{}>",
                        line_of(text, at),
                        String::from_utf8_lossy(name)
                    )));
                }
                if roots > 1 {
                    return Err(xml_err(format!("line {}: a second root element <robot>", line_of(text, at))));
                }
            }
            Ok(())
        };
        match event {
            Event::Start(e) => {
                depth += 1;
                open(e.name().as_ref(), depth)?;
            }
            Event::Empty(e) => open(e.name().as_ref(), depth + 1)?,
            Event::End(_) => depth = depth.saturating_sub(1),
            Event::DocType(_) => {
                return Err(xml_err(format!("line {}: DOCTYPE declarations are not accepted", line_of(text, at))))
            }
            Event::Text(t) if depth == 0 && !t.iter().all(u8::is_ascii_whitespace) => {
                return Err(xml_err(format!("line {}: text outside the <robot> element", line_of(text, at))))
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if depth != 0 {
        return Err(xml_err("the document ends inside an element".into()));
    }
    if roots == 0 {
        return Err(xml_err("no <robot> element".into()));
    }
    Ok(())
}
