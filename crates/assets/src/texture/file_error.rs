//! The [`TextureError`]s that name the file at fault, as the readers and writers build them.

use crate::error::{TextureDataError, TextureError};
use shadeloom_core::LimitError;
use std::path::Path;

pub(super) fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> TextureError + '_ {
    move |source| TextureError::Io {
        path: path.to_path_buf(),
        source,
    }
}

pub(super) fn data_err(path: &Path, error: TextureDataError) -> TextureError {
    TextureError::Data {
        path: Some(path.to_path_buf()),
        error,
    }
}

pub(super) fn invalid(path: &Path, message: impl Into<String>) -> TextureError {
    TextureError::Invalid {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

pub(super) fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

pub(super) fn over_limit(path: &Path) -> impl FnOnce(LimitError) -> TextureError + '_ {
    move |error| TextureError::Limit {
        path: path.to_path_buf(),
        error: Box::new(error),
    }
}
