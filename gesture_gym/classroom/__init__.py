"""The class server: students' browsers send hand landmarks, the server plays the game for each."""
