//! Where in a data file a field is: the dotted path of the field covering a byte offset, for
//! the line and field an error names.

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

pub(super) fn split_index(segment: &str) -> Option<(&str, Option<usize>)> {
    match segment.split_once('[') {
        None => Some((segment, None)),
        Some((key, rest)) => Some((key, Some(rest.strip_suffix(']')?.parse().ok()?))),
    }
}

fn covers(span: &Range<usize>, offset: usize) -> bool {
    span.start <= offset && offset < span.end.max(span.start + 1)
}

/// Pushes onto `path` the keys leading to the field at `offset`; true when found. Tables from a
/// `[header]` span only their header line, so their children are searched whatever the span.
pub(super) fn walk(table: &DeTable, offset: usize, path: &mut Vec<String>) -> bool {
    for (key, value) in table {
        path.push(key.get_ref().to_string());
        if covers(&key.span(), offset) || walk_value(value, offset, path) || covers(&value.span(), offset) {
            return true;
        }
        path.pop();
    }
    false
}

fn walk_value(value: &Spanned<DeValue>, offset: usize, path: &mut Vec<String>) -> bool {
    match value.get_ref() {
        DeValue::Table(t) => walk(t, offset, path),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let before = path.last().cloned();
                if let Some(last) = path.last_mut() {
                    last.push_str(&format!("[{i}]"));
                }
                if walk_value(item, offset, path) || covers(&item.span(), offset) {
                    return true;
                }
                if let (Some(last), Some(b)) = (path.last_mut(), before) {
                    *last = b;
                }
            }
            false
        }
        _ => false,
    }
}
