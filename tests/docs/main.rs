//! The documents agree with the code: the README's and docs/model.md's parameter tables
//! (`WINGROCK_BLESS=1` rewrites them) and the citations of docs/model.md.

mod model_doc;
mod readme;
