//! Scenes in links: the scene's JSON, base64url-encoded, in the URL fragment
//! (`#scene=…`), so that a link opens the layout it was made from and nothing is sent to a
//! server. After the scene come the solve settings as `&key=value` pairs
//! (`&model=hard&solver=highs-wasm&fast=1…`), so that a class opens the scene solved the way
//! its teacher solved it; what they mean is the solve layer's (`SolveSettings::link_params`).

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine as _;

/// Where the native app's share links point: the address `cargo xtask serve` serves.
pub const LOCAL_SERVE_URL: &str = "http://127.0.0.1:8080/";

/// The fragment's key.
pub const FRAGMENT_KEY: &str = "scene=";

/// Longest fragment accepted (characters): a link cannot make the app allocate without bound.
pub const MAX_FRAGMENT_CHARS: usize = 256 * 1024;

/// Base64url without padding (RFC 4648 §5), the `base64` crate's engine.
pub fn encode(bytes: &[u8]) -> String {
    URL_SAFE_NO_PAD.encode(bytes)
}

/// Decodes [`encode`]; `None` for anything that is not canonical base64url without padding:
/// a character outside the alphabet or padding, a length that no byte string has (one
/// character past a multiple of four), or a last character whose unused bits are not zero (so
/// that each byte string has exactly one text, as `encode` writes it).
pub fn decode(text: &str) -> Option<Vec<u8>> {
    URL_SAFE_NO_PAD.decode(text).ok()
}

/// The fragment (without `#`) that carries `scene_json`, then each `(key, value)` of
/// `params` as `&key=value` (keys and values of letters, digits, `.` and `-` only).
pub fn fragment(scene_json: &str, params: &[(&str, String)]) -> String {
    let mut out = format!("{FRAGMENT_KEY}{}", encode(scene_json.as_bytes()));
    for (key, value) in params {
        out.push_str(&format!("&{key}={value}"));
    }
    out
}

/// What a link's fragment carries.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LinkContents {
    /// The scene's JSON.
    pub scene_json: String,
    /// The `key=value` pairs after it, in their order.
    pub params: Vec<(String, String)>,
}

/// The scene JSON a fragment carries: `Ok(None)` when the fragment has no scene, an error
/// naming the problem when it has a broken one.
pub fn scene_from_fragment(fragment: &str) -> Result<Option<String>, String> {
    Ok(read_fragment(fragment)?.map(|c| c.scene_json))
}

/// The scene and the settings a fragment carries ([`fragment`]): `Ok(None)` when it has no
/// scene, an error naming the problem when the scene or a pair is broken.
pub fn read_fragment(fragment: &str) -> Result<Option<LinkContents>, String> {
    let fragment = fragment.trim_start_matches('#');
    let Some(rest) = fragment.strip_prefix(FRAGMENT_KEY) else {
        return Ok(None);
    };
    let mut parts = rest.split('&');
    let data = parts.next().unwrap_or_default();
    let params = parts
        .map(|pair| {
            pair.split_once('=')
                .map(|(k, v)| (k.to_owned(), v.to_owned()))
                .ok_or_else(|| format!("the link's setting '{pair}' is not key=value"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if data.len() > MAX_FRAGMENT_CHARS {
        return Err(format!(
            "the link's scene is {} characters long; at most {MAX_FRAGMENT_CHARS} are accepted",
            data.len()
        ));
    }
    let bytes = decode(data).ok_or("the link's scene is not valid base64url")?;
    let scene_json =
        String::from_utf8(bytes).map_err(|_| "the link's scene is not UTF-8 text".to_owned())?;
    Ok(Some(LinkContents { scene_json, params }))
}

/// A link that opens `scene_json` in the web app, with `params` after it ([`fragment`]).
pub fn share_link(scene_json: &str, params: &[(&str, String)]) -> String {
    format!("{}#{}", page_url(), fragment(scene_json, params))
}

/// The web app's address: natively the local server's, in the browser the page's own.
#[cfg(not(target_arch = "wasm32"))]
fn page_url() -> String {
    LOCAL_SERVE_URL.to_owned()
}

/// The web app's address: natively the local server's, in the browser the page's own.
#[cfg(target_arch = "wasm32")]
fn page_url() -> String {
    web_sys::window()
        .and_then(|w| {
            let l = w.location();
            Some(format!("{}{}", l.origin().ok()?, l.pathname().ok()?))
        })
        .unwrap_or_else(|| LOCAL_SERVE_URL.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_every_length() {
        for n in 0..20 {
            let bytes: Vec<u8> = (0..n).map(|i| (i * 37 + 11) as u8).collect();
            assert_eq!(
                decode(&encode(&bytes)).as_deref(),
                Some(&bytes[..]),
                "length {n}"
            );
        }
        assert_eq!(encode(b"Man"), "TWFu");
        assert_eq!(encode(b"Ma"), "TWE");
    }

    #[test]
    fn only_the_text_encode_writes_decodes() {
        assert_eq!(decode("TWE").as_deref(), Some(&b"Ma"[..]));
        // "TWF" has a set bit past the last byte: not what encode writes for any bytes.
        assert_eq!(decode("TWF"), None);
        assert_eq!(decode("TQ").as_deref(), Some(&b"M"[..]));
        assert_eq!(decode("TR"), None);
        // One character past a multiple of four encodes no byte string.
        assert_eq!(decode("TWFuT"), None);
        assert_eq!(decode("TW=u"), None);
        assert_eq!(decode("").as_deref(), Some(&b""[..]));
    }

    #[test]
    fn fragments_carry_scenes_and_reject_garbage() {
        let json = r#"{"format":"pickmilp-scene/1"}"#;
        assert_eq!(
            scene_from_fragment(&format!("#{}", fragment(json, &[]))),
            Ok(Some(json.to_owned()))
        );
        let with = fragment(json, &[("model", "baseline".into()), ("fast", "0".into())]);
        assert_eq!(
            read_fragment(&with),
            Ok(Some(LinkContents {
                scene_json: json.to_owned(),
                params: vec![
                    ("model".into(), "baseline".into()),
                    ("fast".into(), "0".into())
                ],
            }))
        );
        assert!(read_fragment(&format!("{with}&broken"))
            .expect_err("a pair without =")
            .contains("'broken' is not key=value"));
        assert_eq!(scene_from_fragment("#other"), Ok(None));
        assert!(scene_from_fragment("#scene=***").is_err());
        let huge = format!("scene={}", "A".repeat(MAX_FRAGMENT_CHARS + 1));
        assert!(scene_from_fragment(&huge).is_err());
    }
}
