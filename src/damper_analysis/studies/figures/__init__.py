"""The report's figures, one module per study (matplotlib, PNG; imported only where a
figure is drawn): paper (the paper's studies), verification, accuracy, hypotheses, forced,
measured; common holds what they share. A study names its module (studies/protocol.py
`StudyProtocol.figures`)."""
