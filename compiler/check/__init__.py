"""The consistency gate: OWL DL reasoning (HermiT) and SHACL validation of
a knowledge base before it is compiled, and the findings they report."""
