//! Scalar types and values, as the SSD's connectors (`ssc:Real`, …), its parameter values
//! (`ssv:Real value=…`, …) and the FMUs' variables declare them.

/// The type of a connector or variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarType {
    /// fmi2Real (f64).
    Real,
    /// fmi2Integer (i32).
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
    /// An enumeration: an fmi2Integer with named items.
    Enumeration,
}

impl ScalarType {
    /// From an element's local name (`Real`, `Integer`, …), if it is one.
    pub fn from_element(name: &str) -> Option<ScalarType> {
        Some(match name {
            "Real" => ScalarType::Real,
            "Integer" => ScalarType::Integer,
            "Boolean" => ScalarType::Boolean,
            "String" => ScalarType::String,
            "Enumeration" => ScalarType::Enumeration,
            _ => return None,
        })
    }

    /// The element name.
    pub fn name(self) -> &'static str {
        match self {
            ScalarType::Real => "Real",
            ScalarType::Integer => "Integer",
            ScalarType::Boolean => "Boolean",
            ScalarType::String => "String",
            ScalarType::Enumeration => "Enumeration",
        }
    }
}

/// A parameter value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A real.
    Real(f64),
    /// An integer (also an enumeration's value).
    Integer(i32),
    /// A boolean.
    Boolean(bool),
    /// A string.
    String(String),
}

impl Value {
    /// Parses `text` as a value of type `ty` (`--param` overrides): a real in Rust's f64
    /// syntax, an integer, `true`/`false`/`1`/`0`, or any string.
    pub fn parse(ty: ScalarType, text: &str) -> Result<Value, String> {
        let t = text.trim();
        match ty {
            ScalarType::Real => t
                .parse::<f64>()
                .map(Value::Real)
                .map_err(|_| format!("\"{text}\" is not a Real")),
            ScalarType::Integer | ScalarType::Enumeration => t
                .parse::<i32>()
                .map(Value::Integer)
                .map_err(|_| format!("\"{text}\" is not an Integer")),
            ScalarType::Boolean => match t {
                "true" | "1" => Ok(Value::Boolean(true)),
                "false" | "0" => Ok(Value::Boolean(false)),
                _ => Err(format!("\"{text}\" is not a Boolean (true, false, 1, 0)")),
            },
            ScalarType::String => Ok(Value::String(text.to_string())),
        }
    }

    /// Whether a value of this kind can be given to a variable of type `ty`.
    pub fn fits(&self, ty: ScalarType) -> bool {
        matches!(
            (self, ty),
            (Value::Real(_), ScalarType::Real)
                | (
                    Value::Integer(_),
                    ScalarType::Integer | ScalarType::Enumeration
                )
                | (Value::Boolean(_), ScalarType::Boolean)
                | (Value::String(_), ScalarType::String)
        )
    }

    /// The kind's name.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Real(_) => "Real",
            Value::Integer(_) => "Integer",
            Value::Boolean(_) => "Boolean",
            Value::String(_) => "String",
        }
    }
}
