//! Messages in the user's words: the value as written (cut at 80 characters), the keys that lead
//! to it, and serde-saphyr's library wordings said again in the experiment file's terms.

use serde_saphyr::Location;

/// Longest value echoed in a message, in characters.
pub(super) const SHOWN_CHARS: usize = 80;

/// `s` for a message: whole if short, else its first 80 characters and the length, so a huge
/// value never floods the terminal.
pub(super) fn shown(s: &str) -> String {
    let n = s.chars().count();
    if n <= SHOWN_CHARS {
        return s.to_owned();
    }
    let head: String = s.chars().take(SHOWN_CHARS).collect();
    format!("{head}…({n} characters)")
}

/// The last guard on a message's length: any word longer than 160 characters is cut (values
/// a library echoes whole; `shown` values are shorter), and the whole stays below about 2000
/// characters.
pub(super) fn limit(message: &str) -> String {
    const WORD: usize = 2 * SHOWN_CHARS;
    let long = |w: &str| w.chars().count() > WORD;
    if message.chars().count() <= 2000 && !message.split(' ').any(long) {
        return message.to_owned();
    }
    let cut: Vec<String> = message
        .split(' ')
        .map(|w| {
            if long(w) {
                let head: String = w.chars().take(SHOWN_CHARS).collect();
                format!("{head}…({} characters)", w.chars().count())
            } else {
                w.to_owned()
            }
        })
        .collect();
    let joined = cut.join(" ");
    let n = joined.chars().count();
    if n <= 2000 {
        return joined;
    }
    let head: String = joined.chars().take(2000).collect();
    format!("{head}…({n} characters)")
}

/// The scalar (or one-line flow collection) written at `at` in `text`, as the user wrote it.
pub(super) fn source_at(text: &str, at: Location) -> String {
    scalar_at(text, (at.line(), at.column()))
}

/// [`source_at`] at (line, column), both from 1.
pub(super) fn scalar_at(text: &str, (line, column): (u64, u64)) -> String {
    let Some(line) = (line as usize)
        .checked_sub(1)
        .and_then(|i| text.lines().nth(i))
    else {
        return String::new();
    };
    let rest: String = line
        .chars()
        .skip((column as usize).saturating_sub(1))
        .collect();
    // serde-saphyr places an empty value at its key's colon.
    if rest.starts_with(':') {
        return String::new();
    }
    let mut depth = 0i32;
    let mut quote: Option<char> = None;
    let mut end = rest.len();
    let mut prev = ' ';
    for (i, c) in rest.char_indices() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') if i == 0 || depth > 0 => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') if depth > 0 => {
                depth -= 1;
                if depth == 0 {
                    end = i + 1;
                    break;
                }
            }
            (None, ',' | ']' | '}') if depth == 0 => {
                end = i;
                break;
            }
            (None, '#') if prev == ' ' => {
                end = i;
                break;
            }
            _ => {}
        }
        prev = c;
    }
    rest[..end].trim().to_owned()
}

/// The keys leading to position `at` of `text` (e.g. `["search", "depth"]` for the value of
/// `depth:` in `search:`), read from the text's layout: flow braces on the line, then the block
/// indentation above it. For a key's own position, its parents.
pub(super) fn keys_to(text: &str, at: Location) -> Vec<String> {
    keys_at(text, (at.line(), at.column()))
}

/// [`keys_to`] at (line, column), both from 1.
pub(super) fn keys_at(text: &str, (line, column): (u64, u64)) -> Vec<String> {
    let lines: Vec<&str> = text.lines().collect();
    let Some(i) = (line as usize).checked_sub(1).filter(|&i| i < lines.len()) else {
        return Vec::new();
    };
    let key_of = |s: &str| s.trim().trim_matches(['"', '\'']).to_owned();
    // Flow part: the line up to the column.
    let prefix: String = lines[i]
        .chars()
        .take((column as usize).saturating_sub(1))
        .collect();
    let mut flow: Vec<String> = Vec::new();
    let mut token = String::new();
    let mut last_key: Option<String> = None;
    for c in prefix.chars() {
        match c {
            '{' | '[' => {
                flow.push(last_key.take().unwrap_or_default());
                token.clear();
            }
            '}' | ']' => {
                flow.pop();
                token.clear();
                last_key = None;
            }
            ',' => {
                token.clear();
                last_key = None;
            }
            ':' => {
                last_key = Some(key_of(token.trim_start_matches(['-', ' '])));
                token.clear();
            }
            c => token.push(c),
        }
    }
    // Block part: lines above with less indentation that end in `key:`.
    let indent_of = |l: &str| l.len() - l.trim_start().len();
    let first = prefix.len() - prefix.trim_start().len();
    let mut indent = first;
    let mut block: Vec<String> = Vec::new();
    for l in lines[..i].iter().rev() {
        let content = l.split(" #").next().unwrap_or("");
        if content.trim().is_empty() || content.trim_start().starts_with('#') {
            continue;
        }
        let ind = indent_of(content);
        if ind >= indent {
            continue;
        }
        indent = ind;
        let body = content.trim();
        let body = body.strip_prefix("- ").unwrap_or(body);
        if let Some(key) = body.strip_suffix(':') {
            block.push(key_of(key));
        }
        if ind == 0 {
            break;
        }
    }
    block.reverse();
    block.extend(flow.into_iter().filter(|k| !k.is_empty()));
    block.extend(last_key);
    block
}

/// The kinds of serde-saphyr errors whose own wording speaks of the library (options to set,
/// functions to call, internal budgets) rather than of the file, said again in the user's
/// words. `None` keeps the library's message (it is already about the file).
pub(super) fn reworded(err: &serde_saphyr::Error, text: &str, at: Location) -> Option<String> {
    use serde_saphyr::Error as E;
    use serde_saphyr::budget::BudgetBreach;
    let mut err = err;
    while let E::WithSnippet { error, .. } | E::AliasError { error, .. } = err {
        err = error;
    }
    // "section.key: " before a message about the value at `at`, when the layout names it.
    let key = || {
        let keys = keys_to(text, at);
        if keys.is_empty() {
            String::new()
        } else {
            format!("{}: ", keys.join("."))
        }
    };
    // "section.key " before the value itself.
    let named = || key().replace(": ", " ");
    let shape = |expected: &str| {
        match expected {
            "mapping start" | "mapping" => "a mapping (key: value pairs)",
            "sequence start" | "sequence" => "a list",
            "string scalar" | "scalar" => "a single value",
            other => other,
        }
        .to_owned()
    };
    Some(match err {
        E::DuplicateMappingKey { key: k, .. } => {
            let name = k.clone().unwrap_or_else(|| source_at(text, at));
            let parents = keys_to(text, at);
            let name = shown(name.trim_end_matches(':'));
            if parents.is_empty() {
                format!("the key '{name}' appears twice in this file; keep one")
            } else {
                format!(
                    "the key '{name}' appears twice in {}; keep one",
                    parents.join(".")
                )
            }
        }
        E::MultipleDocuments { .. } => "a second YAML document starts here (a line ---); this \
             file must hold one document: remove the --- line and what follows it, or merge the \
             two"
        .to_owned(),
        E::Budget { breach, .. } => match breach {
            BudgetBreach::Depth { .. } => format!(
                "the file nests lists and mappings deeper than {MAX_NESTING} levels; an \
                 experiment needs at most a few, so look for unclosed brackets or runaway \
                 indentation"
            ),
            _ => "the file is too large or too repetitive to read (more nodes, aliases or \
                  documents than any experiment needs); check it for runaway repetition"
                .to_owned(),
        },
        E::ExternallyTaggedEnumExpectedScalarOrMapping { .. }
        | E::UnexpectedValueForUnitEnumVariant { .. } => {
            format!("{}a single word belongs here, not a list or mapping", key())
        }
        E::NullIntoString { .. } => format!(
            "{}an empty value (nothing, ~ or null) where text belongs; write the text, in \
             quotes if YAML could read it as a number or true/false",
            key()
        ),
        E::Unexpected { expected, .. } => {
            format!("{}expected {} here", key(), shape(expected))
        }
        E::SerdeInvalidType {
            unexpected,
            expected,
            ..
        } => format!(
            "{}{} {} is not valid here; expected {}",
            key(),
            shape(unexpected.split(' ').next().unwrap_or("")),
            shown(&source_at(text, at)),
            shape(expected)
        ),
        E::SerdeUnknownVariant {
            variant, expected, ..
        } => format!(
            "{}'{}' is not valid here; valid: {}",
            key(),
            shown(variant),
            expected.join(", ")
        ),
        E::SerdeUnknownField {
            field, expected, ..
        } => {
            let mut parents = keys_to(text, at);
            if parents.last().is_some_and(|k| k == field) {
                parents.pop();
            }
            unknown_key(&parents.join("."), field, expected)
        }
        E::SerdeMissingField { field, .. } => {
            let parents = keys_to(text, at);
            if parents.is_empty() {
                format!("the key '{field}' is missing; add it")
            } else {
                format!(
                    "the key '{field}' is missing in {}; add it",
                    parents.join(".")
                )
            }
        }
        E::NonFiniteFloat { value, .. } => {
            format!("{}{} is not a finite number", named(), shown(value))
        }
        E::InvalidScalar { ty, .. } => format!(
            "{}{} is not valid here; expected {}",
            named(),
            shown(&source_at(text, at)),
            match *ty {
                "f64" | "f32" => "a number",
                "bool" => "true or false",
                t if t.starts_with('u') || t.starts_with('i') => "a whole number",
                _ => "another value",
            }
        ),
        // The YAML scanner's wording for a plain key over 1024 characters (or one without
        // its ':'), the limit YAML sets for keys written without quotes.
        other if other.to_string().contains("simple key expected ':'") => {
            "a key here is longer than 1024 characters, the most YAML allows for a key written \
             without quotes, or it lacks its ':'; keys of an experiment file are short words \
             followed by ':' on the same line"
                .to_owned()
        }
        _ => return None,
    })
}

/// "unknown key 'deph' in search; did you mean 'depth'? valid keys: depth, hold_s, …": the
/// closest valid key when one is close (Jaro-Winkler similarity 0.8 or more), then all of
/// them. `section` is the dotted path of the mapping ("" at the top of a file).
pub(super) fn unknown_key(section: &str, key: &str, valid: &[&str]) -> String {
    let place = if section.is_empty() {
        String::new()
    } else {
        format!(" in {section}")
    };
    let closest = valid
        .iter()
        .map(|v| (strsim::jaro_winkler(key, v), *v))
        .filter(|(similarity, _)| *similarity >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let hint = match closest {
        Some((_, v)) => format!("; did you mean '{v}'?"),
        None => ";".to_owned(),
    };
    format!(
        "unknown key '{}'{place}{hint} valid keys: {}",
        shown(key),
        valid.join(", ")
    )
}

/// How deep serde-saphyr lets lists and mappings nest (its default budget).
pub(super) const MAX_NESTING: usize = 64;
