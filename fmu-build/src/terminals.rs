//! `terminalsAndIcons/terminalsAndIcons.xml` of an FMI 3.0 archive: the model's terminals
//! ([`wingrock_fmus::terminals`]), each member checked against the variable table (an input or
//! an output of the model, FMI 3.0's `signal` kind).

use fmi_layer::{Causality, Model};
use quick_xml::{
    events::{BytesDecl, Event},
    Writer,
};
use wingrock_fmus::terminals::Terminals;

use crate::package::Entry;

/// Path of the file inside the archive (FMI 3.0 §2.4.9).
pub const PATH: &str = "terminalsAndIcons/terminalsAndIcons.xml";

/// The archive entry of `M`'s terminals.
pub fn entry<M: Model + Terminals>() -> Result<Entry, String> {
    Ok(Entry::new(PATH.to_string(), xml::<M>()?))
}

/// The XML of `M`'s terminals; fails on a member that is not an input or output of `M`.
pub fn xml<M: Model + Terminals>() -> Result<String, String> {
    for t in M::TERMINALS {
        for (member, variable) in t.members {
            let v = M::VARIABLES.iter().find(|v| v.name == *variable);
            if !v.is_some_and(|v| matches!(v.causality, Causality::Input | Causality::Output)) {
                return Err(format!(
                    "terminal {}: member {member} names {variable}, not an input or output of {}",
                    t.name,
                    M::MODEL_IDENTIFIER
                ));
            }
        }
    }
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let written: std::io::Result<()> = (|| {
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        w.create_element("fmiTerminalsAndIcons").with_attribute(("fmiVersion", "3.0")).write_inner_content(|w| {
            w.create_element("Terminals").write_inner_content(|w| {
                for t in M::TERMINALS {
                    let attributes = [
                        ("name", t.name),
                        ("matchingRule", t.matching_rule),
                        ("terminalKind", t.kind),
                        ("description", t.description),
                    ];
                    w.create_element("Terminal").with_attributes(attributes).write_inner_content(|w| {
                        for (member, variable) in t.members {
                            let attributes =
                                [("variableName", *variable), ("memberName", member), ("variableKind", "signal")];
                            w.create_element("TerminalMemberVariable").with_attributes(attributes).write_empty()?;
                        }
                        Ok(())
                    })?;
                }
                Ok(())
            })?;
            Ok(())
        })?;
        Ok(())
    })();
    written.map_err(|e| format!("{PATH}: {e}"))?;
    String::from_utf8(w.into_inner()).map_err(|e| e.to_string())
}
