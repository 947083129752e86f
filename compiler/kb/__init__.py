"""Knowledge bases: the planning ontology, populate (IR -> RDF), extract (RDF -> IR) and KB stores."""
