//! A genome's interface: the fields a task connects to, the inputs it drives with stimuli and
//! the outputs it reads, with their ids, roles and names. Evolution knows a task only through
//! it: the inputs take ids 1, 2, ..., the outputs the ids after them, and hidden fields the
//! ids above every port.

use std::fmt;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::genome::error::InterfaceError;
use crate::genome::Role;

/// One field of an interface.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Port {
    /// Field id.
    pub id: u32,
    /// Input or output.
    pub role: Role,
    /// What it stands for, for people (`small objects`, `robot action`).
    pub name: String,
}

/// The ports of genome files that name no interface: three inputs and one output, the packing
/// task's (every genome file had them before tasks were modules).
const DEFAULT_PORTS: [(&str, Role); 4] = [
    ("small objects", Role::Input),
    ("large objects", Role::Input),
    ("human hand", Role::Input),
    ("robot action", Role::Output),
];

/// The ports of a genome, cheap to clone (genomes share it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Interface {
    ports: Arc<Vec<Port>>,
}

impl Default for Interface {
    fn default() -> Self {
        let ports = DEFAULT_PORTS
            .iter()
            .zip(1..)
            .map(|(&(name, role), id)| Port {
                id,
                role,
                name: name.to_string(),
            })
            .collect();
        Interface {
            ports: Arc::new(ports),
        }
    }
}

impl Interface {
    /// An interface of `inputs` then `outputs`, named in that order: ids 1, 2, ... At least one
    /// of each, every name non-empty and distinct.
    pub fn new(inputs: &[&str], outputs: &[&str]) -> Result<Interface, InterfaceError> {
        let named = inputs
            .iter()
            .map(|n| (*n, Role::Input))
            .chain(outputs.iter().map(|n| (*n, Role::Output)));
        let ports: Vec<Port> = named
            .zip(1..)
            .map(|((name, role), id)| Port {
                id,
                role,
                name: name.to_string(),
            })
            .collect();
        Interface::from_ports(ports)
    }

    /// The interface of `ports` as a genome file lists them, checked: ids 1, 2, ... in order,
    /// inputs before outputs, at least one of each, names non-empty and distinct.
    pub fn from_ports(ports: Vec<Port>) -> Result<Interface, InterfaceError> {
        for (index, port) in ports.iter().enumerate() {
            let expected = index as u32 + 1;
            if port.id != expected {
                return Err(InterfaceError::Id {
                    name: port.name.clone(),
                    id: port.id,
                    expected,
                });
            }
            if port.role == Role::Hidden {
                return Err(InterfaceError::Hidden(port.name.clone()));
            }
            if port.name.trim().is_empty() {
                return Err(InterfaceError::Unnamed(port.id));
            }
            if ports[..index].iter().any(|p| p.name == port.name) {
                return Err(InterfaceError::Duplicate(port.name.clone()));
            }
        }
        let inputs = ports.iter().filter(|p| p.role == Role::Input).count();
        let outputs = ports.len() - inputs;
        if inputs == 0 || outputs == 0 {
            return Err(InterfaceError::Empty { inputs, outputs });
        }
        if ports[..inputs].iter().any(|p| p.role != Role::Input) {
            return Err(InterfaceError::Order);
        }
        Ok(Interface {
            ports: Arc::new(ports),
        })
    }

    /// Every port, inputs first.
    pub fn ports(&self) -> &[Port] {
        &self.ports
    }

    /// The input ports, in id order.
    pub fn inputs(&self) -> impl Iterator<Item = &Port> + '_ {
        self.ports.iter().filter(|p| p.role == Role::Input)
    }

    /// The output ports, in id order.
    pub fn outputs(&self) -> impl Iterator<Item = &Port> + '_ {
        self.ports.iter().filter(|p| p.role == Role::Output)
    }

    /// The port with `id`.
    pub fn port(&self, id: u32) -> Option<&Port> {
        self.ports.get(id.checked_sub(1)? as usize)
    }

    /// The port named `name`.
    pub fn named(&self, name: &str) -> Option<&Port> {
        self.ports.iter().find(|p| p.name == name)
    }

    /// Every id a genome must contain: the ports'.
    pub fn required(&self) -> impl Iterator<Item = u32> + '_ {
        self.ports.iter().map(|p| p.id)
    }

    /// The smallest id a hidden field may have.
    pub fn first_hidden(&self) -> u32 {
        self.ports.len() as u32 + 1
    }

    /// The role a field with `id` must have; `None` for id 0, which no field may use.
    pub fn role_for_id(&self, id: u32) -> Option<Role> {
        match id {
            0 => None,
            _ => Some(self.port(id).map_or(Role::Hidden, |p| p.role)),
        }
    }

    /// What the field with `id` stands for, for messages (`input: small objects`).
    pub fn describe(&self, id: u32) -> String {
        match (id, self.port(id)) {
            (0, _) => "not a valid id".to_string(),
            (_, Some(port)) => format!("{}: {}", port.role, port.name),
            (_, None) => "hidden".to_string(),
        }
    }

    /// The id ranges of the roles, for messages: `inputs are 1-3, the output is 4`.
    pub fn ranges(&self) -> String {
        let span = |ports: Vec<&Port>| match (ports.first(), ports.last()) {
            (Some(a), Some(b)) if a.id == b.id => format!("{}", a.id),
            (Some(a), Some(b)) => format!("{}-{}", a.id, b.id),
            _ => String::new(),
        };
        let inputs: Vec<&Port> = self.inputs().collect();
        let outputs: Vec<&Port> = self.outputs().collect();
        let input_words = if inputs.len() == 1 {
            "the input is"
        } else {
            "inputs are"
        };
        let output_words = if outputs.len() == 1 {
            "the output is"
        } else {
            "the outputs are"
        };
        format!(
            "{input_words} {}, {output_words} {}",
            span(inputs),
            span(outputs)
        )
    }

    /// Whether this is the interface of files that name none (and is left out of them).
    pub fn is_default(&self) -> bool {
        *self == Interface::default()
    }
}

impl fmt::Display for Interface {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names = |ports: Vec<&Port>| {
            ports
                .iter()
                .map(|p| format!("{} {}", p.id, p.name))
                .collect::<Vec<_>>()
                .join(", ")
        };
        write!(
            f,
            "inputs {}; outputs {}",
            names(self.inputs().collect()),
            names(self.outputs().collect())
        )
    }
}

impl Serialize for Interface {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.ports.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Interface {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let ports = Vec::<Port>::deserialize(deserializer)?;
        Interface::from_ports(ports).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_has_three_inputs_and_one_output() {
        let i = Interface::default();
        assert_eq!(i.required().collect::<Vec<_>>(), vec![1, 2, 3, 4]);
        assert_eq!(i.first_hidden(), 5);
        assert_eq!(i.role_for_id(0), None);
        assert_eq!(i.role_for_id(3), Some(Role::Input));
        assert_eq!(i.role_for_id(4), Some(Role::Output));
        assert_eq!(i.role_for_id(5), Some(Role::Hidden));
        assert_eq!(i.role_for_id(u32::MAX), Some(Role::Hidden));
        assert_eq!(i.describe(1), "input: small objects");
        assert_eq!(i.describe(4), "output: robot action");
        assert_eq!(i.ranges(), "inputs are 1-3, the output is 4");
        assert!(i.is_default());
    }

    #[test]
    fn two_outputs_take_the_ids_after_the_inputs() {
        let i = Interface::new(&["small", "large", "hand"], &["to-left", "to-right"])
            .expect("interface");
        assert_eq!(i.first_hidden(), 6);
        assert_eq!(i.role_for_id(5), Some(Role::Output));
        assert_eq!(i.named("to-right").map(|p| p.id), Some(5));
        assert_eq!(i.ranges(), "inputs are 1-3, the outputs are 4-5");
        assert!(!i.is_default());
        let json = serde_json::to_string(&i).expect("json");
        assert_eq!(serde_json::from_str::<Interface>(&json).expect("back"), i);
    }

    #[test]
    fn bad_ports_are_refused() {
        assert!(matches!(
            Interface::new(&[], &["out"]),
            Err(InterfaceError::Empty { .. })
        ));
        assert!(matches!(
            Interface::new(&["a", "a"], &["out"]),
            Err(InterfaceError::Duplicate(_))
        ));
        assert!(matches!(
            Interface::new(&["a", " "], &["out"]),
            Err(InterfaceError::Unnamed(2))
        ));
        let mut ports = Interface::default().ports().to_vec();
        ports.swap(2, 3);
        ports[2].id = 3;
        ports[3].id = 4;
        assert!(matches!(
            Interface::from_ports(ports),
            Err(InterfaceError::Order)
        ));
        let mut ports = Interface::default().ports().to_vec();
        ports[1].id = 7;
        assert!(matches!(
            Interface::from_ports(ports),
            Err(InterfaceError::Id { expected: 2, .. })
        ));
    }
}
